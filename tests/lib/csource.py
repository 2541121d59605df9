# SPDX-License-Identifier: MIT
"""C source helpers the repository's checks share (tests/registry/check.sh, tests/docs/protocol_tables.sh)."""


def strip_c_comments(s):
    """Comments out; string literals and line breaks kept (line numbers stay right)."""
    out, i, n = [], 0, len(s)
    while i < n:
        if s.startswith("/*", i):
            j = s.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * s.count("\n", i, j)); i = j
        elif s.startswith("//", i):
            j = s.find("\n", i)
            i = n if j < 0 else j
        elif s[i] == '"':
            j = i + 1
            while j < n and s[j] != '"' and s[j] != "\n":
                j += 2 if s[j] == "\\" else 1
            out.append(s[i:j + 1]); i = j + 1
        else:
            out.append(s[i]); i += 1
    return "".join(out)


def split_args(s):
    """The top-level comma-separated arguments of a macro call's argument text."""
    args, depth, cur, q = [], 0, [], False
    for ch in s:
        if q:
            cur.append(ch); q = ch != '"'
            continue
        if ch == '"': q = True
        elif ch == "(": depth += 1
        elif ch == ")": depth -= 1
        elif ch == "," and depth == 0:
            args.append("".join(cur).strip()); cur = []; continue
        cur.append(ch)
    args.append("".join(cur).strip())
    return args
