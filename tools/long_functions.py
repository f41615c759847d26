#!/usr/bin/env python3
"""Lists the functions longer than N lines (default 80), counted from the line of the
function's name to its closing brace, in the given folders (default: include, examples,
tools). A heuristic, not a parser: string literals and comments are blanked first, then
each function-like signature's body is found by brace matching. Exits 1 if any is found.

    tools/long_functions.py [N] [folder ...]
"""
import os
import re
import sys

SIGNATURE = re.compile(
    r'^[ \t]*(?:template\s*<[^;{]*>\s*)?(?:[\w:<>,\s\*&~\[\]]+?)\s+'
    r'([~\w:]+(?:<[^()]*>)?(?:::[~\w]+)?)\s*'                      # the name
    r'\(((?:[^;{}()]++|\{\}|\([^()]*\))*+)\)\s*'                    # parameters ({} defaults too)
    r'(?:const)?\s*(?:noexcept(?:\([^)]*\))?)?\s*(?:->\s*[^{;]+)?\s*(?:requires[^{;]+)?'
    r'(?::(?:[^;{}()]++|\([^;]*?\)|\{[^{};]*\})*?)?\{',              # a constructor's initializers
    re.M)
KEYWORDS = {'if', 'for', 'while', 'switch', 'catch', 'return'}


def blanked(text):
    """String and character literals and comments replaced by '_' (newlines kept)."""
    out, i, n = [], 0, len(text)
    fill = lambda s: ''.join(c if c == '\n' else '_' for c in s)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append('_' * (j - i))
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(fill(text[i:j]))
        elif text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            k = text.find('(', i)
            end = text.find(')' + text[i + 2:k] + '"', k)
            j = n if end < 0 else end + k - i
            out.append('""' + fill(text[i + 2:j]))
        elif c in '"\'' and not (c == "'" and i > 0 and text[i - 1].isalnum()):  # 1'000 is a number
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            out.append(c + '_' * (j - i - 1) + c)
            j += 1
        else:
            out.append(c)
            j = i + 1
        i = j
    return ''.join(out)


def long_functions(path, limit):
    text = blanked(open(path, errors='replace').read())
    for m in SIGNATURE.finditer(text):
        if m.group(1) in KEYWORDS:
            continue
        depth, j = 0, m.end() - 1
        while j < len(text):
            if text[j] == '{':
                depth += 1
            elif text[j] == '}':
                depth -= 1
                if depth == 0:
                    break
            j += 1
        first = text.count('\n', 0, m.start(1)) + 1
        lines = text.count('\n', 0, j) + 1 - first + 1
        if lines > limit:
            yield lines, first, m.group(1)


def main(argv):
    limit = int(argv[1]) if len(argv) > 1 and argv[1].isdigit() else 80
    roots = [a for a in argv[1:] if not a.isdigit()] or ['include', 'examples', 'tools']
    found = set()
    for root in roots:
        for folder, _, files in sorted(os.walk(root)):
            for name in sorted(files):
                if name.endswith(('.hpp', '.cpp', '.h')):
                    path = os.path.join(folder, name)
                    for lines, line, fn in long_functions(path, limit):
                        found.add((lines, f'{path}:{line}', fn))
    for lines, where, fn in sorted(found, reverse=True):
        print(f'{lines:4d} {where} {fn}')
    return 1 if found else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
