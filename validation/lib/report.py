#!/usr/bin/env python3
"""Helpers of the validation scripts (Python standard library only).

  report.py section DOC NAME FRAGMENT
      Replace the text between '<!-- BEGIN NAME -->' and '<!-- END NAME -->' in DOC with
      the contents of FRAGMENT (markers appended when missing); DOC is written to a
      temporary file and renamed, so it is never half-written.
  report.py json FILE KEY[.KEY...]
      Print one value of a JSON file ('null' prints as 'nan').
"""
import json
import math
import os
import sys
import tempfile


def section(doc, name, fragment):
    begin, end = f"<!-- BEGIN {name} -->", f"<!-- END {name} -->"
    text = open(doc).read() if os.path.exists(doc) else "# Validation\n"
    body = open(fragment).read().rstrip("\n")
    block = f"{begin}\n{body}\n{end}"
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        _, tail = rest.split(end, 1)
        text = head + block + tail
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(doc)), prefix=".VALIDATION.")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, doc)


def json_value(path, keys):
    v = json.load(open(path))
    for k in keys.split("."):
        v = v[k]
    if v is None or (isinstance(v, float) and math.isnan(v)):
        print("nan")
    else:
        print(v)


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "section":
        section(sys.argv[2], sys.argv[3], sys.argv[4])
    elif len(sys.argv) == 4 and sys.argv[1] == "json":
        json_value(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
