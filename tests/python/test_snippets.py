"""The code blocks of README.md and doc/user-guide.md run as written.

Each block that is not a shell command carries an HTML comment on the line just before it:
- `<!-- runs -->`: a whole `yade` script. It runs here in `yade -n -x`, in an empty folder.
  `<!-- runs, prints: A; B -->` also says what it prints, each item either `LABEL about VALUE
  (within P%)` (the first number after LABEL on the first stdout line holding it) or a text that
  stdout contains.
- `<!-- fragment of PATH -->`: lines of the script PATH (relative to the repository), which runs
  them whole; PATH sets every name the fragment sets or passes by keyword.
- `<!-- formula -->`: not code; `<!-- output -->`: what a script prints. Blocks of `RESULT` lines,
  the examples' output, are taken as output without it.
- `<!-- shell -->`: shell commands. Blocks whose every line starts with a command such as `yade`,
  `bash` or `/usr/bin/python3` are taken as shell without it.
A block with none of these fails `test_every_code_block_is_marked`."""
import os
import re
import subprocess

import pytest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
PAGES = ['README.md', os.path.join('doc', 'user-guide.md')]
MARKER = re.compile(r'^\s*<!--\s*(.*?)\s*-->\s*$')
SHELL = re.compile(r'^(?:[A-Za-z_][A-Za-z0-9_]*=\S*\s+)*'
                   r'(?:yade(?:-batch)?|bash|sh|cd|cpack|cmake|ctest|apt-get|/usr/bin/python3|python3|\./\S+)(?:\s|$)')
ABOUT = re.compile(r'^(\S+) about (\S+) \(within ([0-9.]+)%\)$')
NUMBER = re.compile(r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?')


def codeBlocks(page):
    """Yields (line number, marker text or None, code, fence language or None) for every indented
    or fenced code block of the page."""
    with open(os.path.join(REPO, page)) as f:
        lines = f.read().split('\n')

    def marker(start):
        k = start - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        m = MARKER.match(lines[k]) if k >= 0 else None
        return m.group(1) if m else None

    i = 0
    while i < len(lines):
        line = lines[i]
        fence = re.match(r'^\s*(```|~~~)\s*(\S*)', line)
        if fence:
            j = i + 1
            while j < len(lines) and not lines[j].lstrip().startswith(fence.group(1)):
                j += 1
            yield i + 1, marker(i), '\n'.join(lines[i + 1:j]), fence.group(2) or ''
            i = j + 1
            continue
        previous = lines[i - 1] if i else ''
        opens = not previous.strip() or previous.startswith('#') or MARKER.match(previous)
        if line.startswith('    ') and line.strip() and opens:
            j = i
            while j < len(lines) and (lines[j].startswith('    ') or not lines[j].strip()):
                j += 1
            while not lines[j - 1].strip():
                j -= 1
            yield i + 1, marker(i), '\n'.join(text[4:] for text in lines[i:j]), None
            i = j
            continue
        i += 1


def isShell(code, language):
    if language is not None and language in ('sh', 'bash', 'shell', 'console'):
        return True
    commands = [line for line in code.split('\n') if line.strip() and not line.lstrip().startswith('#')]
    return bool(commands) and all(SHELL.match(line.strip()) for line in commands)


def isOutput(code):
    lines = [line for line in code.split('\n') if line.strip()]
    return bool(lines) and all(line.startswith('RESULT ') for line in lines)


def allBlocks():
    return [(page, number, mark, code, language) for page in PAGES
            for number, mark, code, language in codeBlocks(page)]


def runnableBlocks():
    return [pytest.param(code, mark, id=f'{page}:{number}') for page, number, mark, code, _ in allBlocks()
            if mark is not None and re.match(r'runs\b', mark)]


def test_every_code_block_is_marked():
    unmarked, unknown, missing = [], [], []
    for page, number, mark, code, language in allBlocks():
        where = f'{page}:{number}'
        if mark is None:
            if not (isShell(code, language) or isOutput(code)):
                unmarked.append(where)
        elif mark.startswith('fragment of '):
            path = mark[len('fragment of '):].strip()
            if not os.path.isfile(os.path.join(REPO, path)):
                missing.append(f'{where}: {path}')
                continue
            with open(os.path.join(REPO, path)) as f:
                script = f.read()
            # the names the fragment sets or passes by keyword are the script's too
            names = set(re.findall(r'([A-Za-z_]\w*)\s*=(?!=)', code))
            absent = sorted(name for name in names if not re.search(rf'\b{name}\s*=(?!=)', script))
            if absent:
                missing.append(f'{where}: {path} sets no {", ".join(absent)}')
        elif not (re.match(r'runs(?:$|, prints: .+)', mark) or mark in ('formula', 'output', 'shell')):
            unknown.append(f'{where}: {mark}')
    assert unmarked == [], ('mark each code block "<!-- runs -->", "<!-- fragment of PATH -->", '
                            '"<!-- formula -->", "<!-- output -->" or "<!-- shell -->" (see tests/python/test_snippets.py): '
                            + ', '.join(unmarked))
    assert unknown == [], 'unknown code block markers: ' + ', '.join(unknown)
    assert missing == [], 'fragments that no script holds: ' + ', '.join(missing)


def test_the_guide_and_the_readme_hold_runnable_scripts():
    pages = {param.id.split(':')[0] for param in runnableBlocks()}
    assert pages == set(PAGES)


def expectations(mark):
    """The checks of a `runs, prints: ...` marker: ('about', label, value, relative tolerance) or
    ('text', text)."""
    if ', prints: ' not in mark:
        return []
    checks = []
    for item in mark.split(', prints: ', 1)[1].split(';'):
        item = item.strip()
        about = ABOUT.match(item)
        if about:
            checks.append(('about', about.group(1), float(about.group(2)), float(about.group(3)) / 100))
        else:
            checks.append(('text', item))
    return checks


@pytest.mark.parametrize('code, mark', runnableBlocks())
def test_snippet_runs_as_written(code, mark, tmp_path):
    script = tmp_path / 'snippet.py'
    script.write_text(code + '\n')
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'])
    out = subprocess.run(['yade', '-n', '-x', str(script)], cwd=tmp_path, capture_output=True, text=True,
                         env=env, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    for check in expectations(mark):
        if check[0] == 'text':
            assert check[1] in out.stdout, (check, out.stdout)
            continue
        _, label, value, tolerance = check
        line = next((text for text in out.stdout.splitlines() if re.search(rf'(?<!\w){re.escape(label)}(?!\w)', text)), None)
        assert line is not None, (label, out.stdout)
        number = NUMBER.search(line.split(label, 1)[1])
        assert number is not None, (label, line)
        assert float(number.group(0)) == pytest.approx(value, rel=tolerance), (label, line)
