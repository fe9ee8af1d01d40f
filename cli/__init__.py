"""``pipechain``, the command line, on click: the top layer, which may import every other.

:mod:`cli.main` holds the group and :func:`cli.main.main`; :mod:`cli.io` reads specs
and writes answers; :mod:`cli.params` the parameter types and shared options; one
module per command family under :mod:`cli.commands`.  Nothing below imports ``cli``.
"""
