"""The ``pipechain`` commands, one module per family; :mod:`cli.main` adds them to the group."""
