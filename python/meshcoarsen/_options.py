"""The coarsening options as the library's table gives them
(mco_coarsen_option_at: name, kind, range, default, help), and their setting
by name through the library's parser (mco_coarsen_option_parse), so that
coarsen(), batch() and the program take the same options with the same
defaults, ranges and messages; none of them is written here."""

import numbers

from ._binding import ffi, lib

_KINDS = {
    lib.MCO_OPTION_VERTICES: "vertices",
    lib.MCO_OPTION_SEED: "seed",
    lib.MCO_OPTION_COUNT: "count",
    lib.MCO_OPTION_REAL: "real",
    lib.MCO_OPTION_CHOICE: "choice",
}


def _string(pointer):
    return None if pointer == ffi.NULL else ffi.string(pointer).decode("utf-8")


def _entry(info):
    choices = []
    while info.choices != ffi.NULL and info.choices[len(choices)] != ffi.NULL:
        choices.append(ffi.string(info.choices[len(choices)]).decode("utf-8"))
    kind = _KINDS[info.kind]
    name = _string(info.name)
    entry = {
        "name": name,  # the program's: --min-handle
        "keyword": name.replace("-", "_"),  # the package's: min_handle
        "flag": ("--" if len(name) > 1 else "-") + name,
        "kind": kind,
        "value_name": _string(info.value_name),
        "what": _string(info.what),
        "min_meaning": _string(info.min_meaning),
        "help": _string(info.help),
    }
    if kind == "count":
        entry.update(min=int(info.min), max=int(info.max), default=int(info.default_value))
    elif kind == "real":
        entry.update(min=info.min, max=info.max, default=info.default_value)
    elif kind == "seed":
        entry.update(default=int(info.default_value))
    elif kind == "choice":
        entry.update(choices=choices, default=choices[0])
    return entry


TABLE = [_entry(lib.mco_coarsen_option_at(i)) for i in range(lib.mco_coarsen_option_count())]
# the options given by keyword (n is an argument of its own)
KEYWORDS = {entry["keyword"]: entry for entry in TABLE if entry["kind"] != "vertices"}


def text(value):
    """A Python value as the text the program's command line gives the
    parser: a whole number as such, a real number as the shortest text of
    its double (read back exactly), a string as it is; anything else (True,
    a list) as its repr, which the parser refuses with its message."""
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    return repr(value)


def set_option(options, name, value):
    """Sets option `name` (min_handle or min-handle) of an mco_coarsen_options
    from `value` with the library's parser; ValueError with the library's
    message (the option, what it takes and the value given) when it refuses
    the name or the value."""
    message = ffi.new("char[]", 1200)
    r = lib.mco_coarsen_option_parse(
        options, str(name).encode("utf-8", "replace"), text(value).encode("utf-8", "replace"), message, len(message)
    )
    if r != lib.MCO_OK:
        raise ValueError(ffi.string(message).decode("utf-8", "replace"))


def n_text(n):
    """n as the program's -n takes it: an int a vertex count ("2000"), a
    float a share of the cleaned input's vertices ("5%" for 0.05), a string
    as it is ("5%"); the library's parser checks it (set_option "n")."""
    if isinstance(n, str):
        return n
    if isinstance(n, numbers.Integral) and not isinstance(n, bool):
        return str(int(n))
    if isinstance(n, numbers.Real) and not isinstance(n, bool):
        return "%.15g%%" % (100.0 * float(n))
    raise ValueError("n must be a vertex count (int), a share in (0, 1] (float) or 'P%%', not %r" % (n,))


def set_options(options, given):
    """Every option of the dict `given` set on `options` (in its order: the
    first one refused raises); None is an option not given (the library's
    default)."""
    for name, value in given.items():
        if value is not None:
            set_option(options, name, value)


def describe(entry):
    """One option's line: what it does, the values it takes, its default."""
    kind = entry["kind"]
    if kind in ("count", "real"):
        low = "%g%s" % (entry["min"], " (%s)" % entry["min_meaning"] if entry["min_meaning"] else "")
        tail = "%s to %g, default %g" % (low, entry["max"], entry["default"])
    elif kind == "seed":
        tail = "%s, default %d" % (entry["what"], entry["default"])
    elif kind == "choice":
        tail = "default %r" % entry["default"]
    else:
        tail = entry["what"]
    return "%s=%s: %s; %s" % (entry["keyword"], entry["value_name"], entry["help"], tail)
