"""One line for a file the scripts cannot read or write (an OSError), instead of a traceback."""


def os_error_line(e):
    """`path: reason` of an OSError, e.g. `out/report: Not a directory`."""
    where = e.filename if e.filename is not None else "(no file named)"
    if e.filename2 is not None:
        where = f"{where} -> {e.filename2}"
    return f"{where}: {e.strerror or e}"
