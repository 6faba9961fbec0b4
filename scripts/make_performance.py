# Assembles doc/performance.md from the tables the benchmarks wrote into doc/perf/ (each run with
# --table doc/perf/<name>.md): every block between "<!-- doc/perf/<name>.md -->" and "<!-- end -->"
# is replaced by that file. A test checks that the page holds the files as they are.
# Run with:  /usr/bin/python3 scripts/make_performance.py
import os
import re
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
PAGE = os.path.join(ROOT, 'doc', 'performance.md')
BLOCK = re.compile(r'(<!-- (doc/perf/[\w.-]+\.md) -->\n)(.*?)(<!-- end -->)', re.DOTALL)


def assembled(page):
    def fill(m):
        with open(os.path.join(ROOT, m.group(2))) as f:
            return m.group(1) + f.read() + m.group(4)
    return BLOCK.sub(fill, page)


if __name__ == '__main__':
    with open(PAGE) as f:
        page = f.read()
    if not BLOCK.search(page):
        sys.exit('make_performance: doc/performance.md includes no doc/perf/ table')
    with open(PAGE, 'w') as f:
        f.write(assembled(page))
    print('wrote', PAGE)
