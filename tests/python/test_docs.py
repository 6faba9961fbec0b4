"""The documentation holds together: the files speak of the project, not of its history; relative
links resolve; every section of doc/model.md that the code cites exists."""
import os
import re
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def trackedTextFiles():
    names = subprocess.run(['git', 'ls-files'], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for name in names:
        path = os.path.join(ROOT, name)
        if not os.path.isfile(path):
            continue
        with open(path, 'rb') as f:
            data = f.read()
        if b'\0' not in data:
            yield name, data.decode('utf-8', errors='replace')


def test_no_file_names_a_session_or_an_issue():
    history = re.compile(r'\b(sessions?|issues?)\s+\d+', re.IGNORECASE)
    found = [f'{name}:{text.count(chr(10), 0, m.start()) + 1}: {m.group(0)}'
             for name, text in trackedTextFiles() for m in history.finditer(text)]
    assert found == [], 'history belongs in git log:\n' + '\n'.join(found)


def test_relative_links_resolve():
    pages = ['README.md'] + sorted(os.path.join('doc', n) for n in os.listdir(os.path.join(ROOT, 'doc')) if n.endswith('.md'))
    broken = []
    for page in pages:
        with open(os.path.join(ROOT, page)) as f:
            text = f.read()
        for target in re.findall(r'\]\(([^)\s]+)\)', text):
            if re.match(r'[a-z]+:', target) or target.startswith('#'):
                continue
            path = os.path.normpath(os.path.join(ROOT, os.path.dirname(page), target.split('#')[0]))
            if not path.startswith(ROOT) or not os.path.exists(path):
                broken.append(f'{page}: {target}')
    assert broken == []


def test_every_cited_section_of_the_model_exists():
    with open(os.path.join(ROOT, 'doc', 'model.md')) as f:
        sections = {int(n) for n in re.findall(r'^## (\d+)\.', f.read(), re.MULTILINE)}
    cited = {}
    for name, text in trackedTextFiles():
        for m in re.finditer(r'doc/model\.md sections? ((?:\d+(?:, | and |-)?)+)', text):
            for n in re.findall(r'\d+', m.group(1)):
                cited.setdefault(int(n), name)
    assert cited, 'the code cites doc/model.md'
    missing = {n: name for n, name in cited.items() if n not in sections}
    assert missing == {}


def test_the_attribute_reference_is_up_to_date_and_help_shows_it():
    from simplifiedfluid import SimplifiedFluidEngine, attributes, outputs
    with open(os.path.join(ROOT, 'doc', 'attributes.md')) as f:
        assert f.read() == outputs.referencePage(), 'run scripts/make_references.py'
    assert outputs.referencePage().startswith(attributes.referenceTable())
    text = SimplifiedFluidEngine.__doc__
    for o in outputs.OUTPUTS:
        assert o.describe() in text and f'`{o.call}`' in outputs.referenceTable()
    for a in attributes.ATTRIBUTES:
        assert a.describe() in text
        assert a.accepts and a.stale[-1] == 'field'
    region = next(a for a in attributes.ATTRIBUTES if a.name == 'region')
    assert (region.unit, region.stale) == ('m', ('grid', 'field'))
    verbosity = next(a for a in attributes.ATTRIBUTES if a.name == 'verbosity')
    assert verbosity.accepts == 'one of 0, 1, 2'


def test_every_output_of_the_engine_has_a_row_in_the_outputs_table():
    """Every public name of the engine that is not an attribute nor YADE's own (Engine, PyRunner)."""
    from yade import wrapper
    from simplifiedfluid import SimplifiedFluidEngine, attributes, outputs
    yades = set(dir(wrapper.PyRunner))
    public = {n for n in dir(SimplifiedFluidEngine) if not n.startswith('_')} - {a.name for a in attributes.ATTRIBUTES} - yades
    rows = [o.name for o in outputs.OUTPUTS]
    assert len(rows) == len(set(rows)) and set(rows) == public
    assert {'fluidForce', 'dragForce', 'profile', 'plotData', 'levelResiduals', 'ownedCells', 'stepMode'} <= public
    row = {o.name: o for o in outputs.OUTPUTS}
    assert "only with buoyancy='pressureGradient'" in row['pressureGradient'].meaning
    assert "'pressureGradient' dp/dd [Pa/m], the last only with buoyancy='pressureGradient'" in row['profile'].meaning
    assert "'pressureDrop' [Pa] (the pressure less hydrostatic, across the region) only with buoyancy='pressureGradient'" \
        in row['plotData'].meaning
    for o in outputs.OUTPUTS:  # help(engine.name) of a read-only attribute is its row
        if o.kind == 'attribute':
            assert isinstance(getattr(SimplifiedFluidEngine, o.name), property) and getattr(SimplifiedFluidEngine, o.name).__doc__ == o.describe()
        else:
            assert callable(getattr(SimplifiedFluidEngine, o.name))


def test_help_names_the_model_page_where_it_is():
    """In a build tree, the source tree's doc/model.md; installed, /usr/share/doc/yade-simplifiedfluid/model.md."""
    from simplifiedfluid import SimplifiedFluidEngine, documentation
    model = documentation.documentPath('model.md')
    assert os.path.isfile(model) and model in SimplifiedFluidEngine.__doc__.splitlines()[0]
    assert documentation.documentPath('attributes.md') in SimplifiedFluidEngine.__doc__
    if os.path.isfile(os.path.join(os.environ['SFE_PYTHONPATH'], '..', 'CMakeCache.txt')):
        assert os.path.samefile(model, os.path.join(ROOT, 'doc', 'model.md'))


def test_the_guide_has_no_paragraph_over_600_characters():
    """Tables aside; a list item counts as its own paragraph."""
    with open(os.path.join(ROOT, 'doc', 'user-guide.md')) as f:
        text = f.read()
    long = []
    for block in re.split(r'\n\s*\n', text):
        if block.lstrip().startswith('|') or block.lstrip().startswith('## ') and '\n|' in block:
            continue
        for item in re.split(r'\n(?=\s*(?:- |\d+\. ))', block):
            if len(item) > 600 and not item.lstrip().startswith('|'):
                long.append(item[:80])
    assert long == []


def test_the_performance_page_holds_the_benchmarks_tables():
    import importlib.util
    spec = importlib.util.spec_from_file_location('make_performance', os.path.join(ROOT, 'scripts', 'make_performance.py'))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    with open(module.PAGE) as f:
        page = f.read()
    included = module.BLOCK.findall(page)
    assert {name for _, name, _, _ in included} >= {'doc/perf/bench_step.md', 'doc/perf/bench_bed.md', 'doc/perf/bench_interactive.md'}
    assert page == module.assembled(page), 'run scripts/make_performance.py'
