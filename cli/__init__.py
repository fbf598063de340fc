"""The ``sgm`` command line: thin click commands over :mod:`sass` and :mod:`sgm`."""
