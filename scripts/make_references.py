# Writes the generated reference pages: doc/command-reference.md from the command's keyword table,
# and doc/attributes.md from the attribute and output tables. Tests compare both with their generators.
# Run with:  PYTHONPATH=build/py /usr/bin/python3 scripts/make_references.py
import glob
import os
import sys

sys.path[1:1] = glob.glob('/usr/lib/*-linux-gnu/yade-double/py')
from simplifiedfluid import command, outputs  # noqa: E402

doc = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'doc')
for name, table in (('command-reference.md', command.referenceTable), ('attributes.md', outputs.referencePage)):
    path = os.path.normpath(os.path.join(doc, name))
    with open(path, 'w') as f:
        f.write(table())
    print('wrote', path)
