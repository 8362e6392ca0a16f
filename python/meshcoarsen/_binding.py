"""Loads libmeshcoarsen through cffi (ABI mode) with the declarations of its
own public header, so that the structs' layout is the header's: the
preprocessor lines, the export marks and the C++ guard are left out, and
cffi lays the structs out as the C compiler does. The header's whole-number
constants (MCO_DEFAULT_COMPARE_SAMPLES, ...) are in `constants`. Loading
tunes the process's allocator as the program does (mco_tune_allocator: the
lower peak of memory of big runs)."""

import os
import re

from cffi import FFI

from . import _config


def _declarations(header_text):
    lines, skipping, depth, numbers = [], False, 0, {}
    for line in header_text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#"):
            directive = stripped[1:].strip()
            number = re.match(r"define\s+(MCO_\w+)\s+(\d+)$", directive)
            if number:  # whole-number constants, written out where they size arrays
                numbers[number.group(1)] = number.group(2)
            if directive.startswith("ifdef __cplusplus"):
                skipping, depth = True, 0
            elif skipping and directive.startswith("if"):
                depth += 1
            elif skipping and directive.startswith("endif"):
                if depth == 0:
                    skipping = False
                else:
                    depth -= 1
            continue
        if not skipping:
            lines.append(line)
    text = "\n".join(lines)
    for name, value in numbers.items():
        text = re.sub(r"\b%s\b" % name, value, text)
    return re.sub(r"\bMCO_API\s+", "", text), {name: int(value) for name, value in numbers.items()}


def _load():
    library = os.environ.get("MESHCOARSEN_LIBRARY", _config.LIBRARY)
    header = os.environ.get("MESHCOARSEN_HEADER", _config.HEADER)
    with open(header, encoding="utf-8") as f:
        text = f.read()
    ffi = FFI()
    declarations, constants = _declarations(text)
    ffi.cdef(declarations)
    lib = ffi.dlopen(library)
    wanted = re.search(r'#define MCO_VERSION_STRING "([^"]*)"', text).group(1)
    linked = ffi.string(lib.mco_version()).decode()
    if linked != wanted:
        raise ImportError(
            "meshcoarsen: the library %s is version %s, its header %s says %s"
            % (library, linked, header, wanted)
        )
    lib.mco_tune_allocator()
    return ffi, lib, linked, constants["MCO_JSON_VERSION"], constants


ffi, lib, version, json_version, constants = _load()
