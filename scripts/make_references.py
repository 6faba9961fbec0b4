# Writes doc/command-reference.md from the command's keyword table.
# Run with:  PYTHONPATH=build/py /usr/bin/python3 scripts/make_command_reference.py
import glob
import os
import sys

sys.path[1:1] = glob.glob('/usr/lib/*-linux-gnu/yade-double/py')
from simplifiedfluid.command import referenceTable  # noqa: E402

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'doc', 'command-reference.md')
with open(path, 'w') as f:
    f.write(referenceTable())
print('wrote', os.path.normpath(path))
