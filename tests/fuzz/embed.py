#!/usr/bin/env python3
"""embed.py IN OUT NAME: writes a C header holding IN's bytes as the
NUL-terminated string NAME (so a fuzz target needs no file at run time)."""
import sys

data = open(sys.argv[1], "rb").read()
with open(sys.argv[2], "w", encoding="ascii") as out:
    out.write(f"static const char {sys.argv[3]}[] =\n")
    for i in range(0, len(data), 64):
        chunk = "".join(f"\\x{b:02x}" for b in data[i:i + 64])
        out.write(f'    "{chunk}"\n')
    out.write(";\n")
