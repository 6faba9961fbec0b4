"""Where the documentation is, for help() to name: the Debian package installs doc/*.md and
scripts/examples/ under /usr/share/doc/yade-simplifiedfluid; a build tree uses its source tree's doc/."""
import os

__all__ = ['INSTALLED_DOC_DIR', 'documentationDir', 'documentPath']

INSTALLED_DOC_DIR = '/usr/share/doc/yade-simplifiedfluid'
_PACKAGE = os.path.dirname(os.path.abspath(__file__))


def _sourceDocOfBuildTree():
    """<source>/doc when this package is a build tree's py/simplifiedfluid (its CMakeCache.txt names the
    source), else None."""
    cache = os.path.join(_PACKAGE, '..', '..', 'CMakeCache.txt')
    try:
        with open(cache) as f:
            for line in f:
                if line.startswith('CMAKE_HOME_DIRECTORY:'):
                    doc = os.path.join(line.split('=', 1)[1].strip(), 'doc')
                    return doc if os.path.isdir(doc) else None
    except OSError:
        pass
    return None


def documentationDir():
    """The folder that holds model.md: beside an installed package (<prefix>/lib/python3/dist-packages
    -> <prefix>/share/doc/yade-simplifiedfluid), the source doc/ of a build tree, or INSTALLED_DOC_DIR."""
    prefix = os.path.normpath(os.path.join(_PACKAGE, '..', '..', '..', '..'))
    beside = os.path.join(prefix, 'share', 'doc', 'yade-simplifiedfluid')
    if os.path.isfile(os.path.join(beside, 'model.md')):
        return beside
    return _sourceDocOfBuildTree() or INSTALLED_DOC_DIR


def documentPath(name):
    """The path of one page, e.g. documentPath('model.md')."""
    return os.path.join(documentationDir(), name)
