"""The ``pandapen`` command line: a thin click front end over the pandapen library."""

__all__: list[str] = []
