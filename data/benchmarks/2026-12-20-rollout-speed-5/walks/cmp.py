import csv, sys, glob, os
d = sys.argv[1]
worst_all = 0
for f in sorted(glob.glob(f"{d}/*_old.csv")):
    name = os.path.basename(f)[:-8]
    a = list(csv.DictReader(open(f))); b = list(csv.DictReader(open(f"{d}/{name}_new.csv")))
    n = min(len(a), len(b))
    ds = [abs(float(x['stride']) - float(y['stride'])) for x, y in zip(a, b)]
    dz = [abs(float(x['side_step']) - float(y['side_step'])) for x, y in zip(a, b)]
    first5 = [i for i in range(n) if float(a[i]['time']) <= 5.0]
    m5 = max(max(ds[i], dz[i]) for i in first5)
    m = max(max(ds), max(dz))
    late = [i for i in range(n) if float(a[i]['time']) > 5.0]
    ml = max(max(ds[i], dz[i]) for i in late) if late else 0
    ident = open(f).read() == open(f"{d}/{name}_new.csv").read()
    print(f"{name:8s} steps {len(a)}/{len(b)}  max |d stride|,|d side| first 5 s: {100*m5:.2f} cm, after 5 s: {100*ml:.2f} cm (stride {100*max(ds):.2f}, side {100*max(dz):.2f}) identical={ident}")
