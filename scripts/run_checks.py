# Runs YADE's own check runner, the one `yade --check` runs, on this project's checks alone, from
# the source tree (the installed package puts them in YADE's checks folder, where `yade --check`
# finds them beside YADE's own):
#   yade -n -x scripts/run_checks.py [folder]      (default: scripts/checks)
import os
import sys

checksPath = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), 'checks'))
execfile(os.path.join(libDir, 'py', 'yade', 'tests', 'checks', 'checkList.py'))  # noqa: F821 (YADE's globals)
