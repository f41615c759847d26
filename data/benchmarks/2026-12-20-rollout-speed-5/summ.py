import json, statistics as st, glob, sys
def load(f, key):
    for b in json.load(open(f))['benchmarks']:
        if key in b['name'] and 'real_time_factor' in b:
            per = 1000.0 * b['real_time'] / b['simulated_s']
            d = {k[:-4]: per * b[k] / 100 for k in b if k.endswith('_pct')}
            d['rtf'] = b['real_time_factor']; d['plcall'] = b.get('planner_ms_per_call', 0)
            return d
R = range(1, 11)
old = [load(f'old_{i}.json', 'BM_WalkLoop/10/') for i in R]
base = [load(f'base_{i}.json', 'stride_cm:10') for i in R]
new = [load(f'new_{i}.json', 'stride_cm:10') for i in R]
new2 = [load(f'new_{i}.json', 'stride_cm:20') for i in R]
keys = ['rtf', 'simulation', 'model_osc_setup', 'qp', 'planner', 'plcall']
for k in keys:
    row = []
    for s in (old, base, new, new2):
        v = [x[k] for x in s]; row.append(f"{st.median(v):7.3f} [{min(v):.2f}-{max(v):.2f}]")
    if k == 'rtf':
        rb = [n[k] / b[k] for n, b in zip(new, base)]; ro = [n[k] / o[k] for n, o in zip(new, old)]
    else:
        rb = [b[k] / n[k] for n, b in zip(new, base)]; ro = [o[k] / n[k] for n, o in zip(new, old)]
    print(f"{k:16s} " + " | ".join(row) + f" | new vs base {st.median(rb):.3f} [{min(rb):.2f}-{max(rb):.2f}] | new vs old {st.median(ro):.2f} [{min(ro):.2f}-{max(ro):.2f}]")
