"""The engine across O.save / O.load. YADE saves a PyRunner as its command string, so the command
carries the engine's token and the settings the user gave, as a Python literal after a comment
mark; a reloaded scene's plain PyRunner is replaced by the engine rebuilt from it (hosting.py).
The token names the engine, not a place in memory: the rebuilt engine keeps it, so the command
that YADE saves again after a reload is the same.

Only plain values survive: numbers, strings, booleans, None and sequences of them (Vector3 and
numpy arrays become tuples). A yade.pack predicate or a callable cannot be saved; its name is
listed, and the reloaded engine stops with an error that says what to set again.
"""
import ast
import uuid
from numbers import Integral, Real

__all__ = ['engineCommand', 'savedSettings', 'commandToken', 'newToken', 'UNSAVED']

_CALL = "__import__('simplifiedfluid.engine').engine._runEngine({token})"
_MARK = '  # simplifiedfluid settings: '
UNSAVED = '_unsaved'


class _NotLiteral(Exception):
    pass


def _literal(value):
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value)
    if callable(value):
        raise _NotLiteral
    try:
        items = list(value)
    except TypeError:
        raise _NotLiteral from None
    return tuple(_literal(v) for v in items)


def newToken():
    """A token for a new engine: unique across processes, so a loaded scene's engines keep theirs."""
    return uuid.uuid4().hex[:16]


def engineCommand(token, given):
    """The PyRunner command of the engine `token` (newToken) with the settings `given` (name -> value)."""
    settings, unsaved = {}, []
    for name, value in given.items():
        try:
            settings[name] = _literal(value)
        except _NotLiteral:
            unsaved.append(name)
    if unsaved:
        settings[UNSAVED] = tuple(unsaved)
    return _CALL.format(token=repr(token)) + _MARK + repr(settings)


def commandToken(command):
    """The engine token of a command made by engineCommand; None if it is not one."""
    head, mark, _ = command.partition(_MARK)
    prefix, _, rest = _CALL.partition('{token}')
    if not mark or not head.startswith(prefix) or not head.endswith(rest):
        return None
    token = head[len(prefix):len(head) - len(rest)]
    if len(token) > 2 and token[0] == token[-1] == "'" and token[1:-1].isalnum():
        return token[1:-1]
    return token if token.isdigit() else None  # a scene saved with a numeric token


def savedSettings(command, token):
    """The settings in a command made by engineCommand for `token`; None if it is not one."""
    head, mark, tail = command.partition(_MARK)
    if not mark or commandToken(command) != token:
        return None
    return ast.literal_eval(tail)
