"""Run a docs page's code and check what its comments say it prints.

Every ``python`` block of a page runs, in order, in one namespace (later blocks use what
earlier ones defined). A MyST comment on the line before a block changes that:
``% test: skip (reason)`` leaves it out and ``% test: slow`` runs it only with ``-m slow``.

A comment on a ``print(...)`` line states what the line prints, and is checked::

    print(r.status.value, round(r.t_X(0.7), 3))   # reached_x1 0.972
    print(small.t_X(0.7))                         # 51.4285...
    print(f"{r.volume_drift:.1e}")                # < 1e-12: conserved to round-off
    print(nu, r.status.value)                     # 5.0 reached_x0; -5.0 reached_x1

The comment and the printed text are read as words and numbers (punctuation is ignored)
and compared in order until the printed text runs out, so prose may follow the claim:

* a word must be the printed word;
* a number must agree to the digits shown, within half a unit of its last digit
  (``0.97205`` claims 0.972045 <= x <= 0.972055); with a trailing ``...`` the digits shown
  are the leading ones (``51.4285...`` claims 51.4285 <= x < 51.4286);
* ``<`` or ``>`` before a number claims a bound instead;
* ``...`` on its own ends the claim (the rest of the output is not stated).

A line that prints several times (in a loop) states each output in turn, separated by ``;``.
"""

from __future__ import annotations

import re
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path

_FENCE = re.compile(
    r"^(?:% test: (?P<marker>skip|slow)[^\n]*\n)?```python\n(?P<code>.*?)^```",
    re.MULTILINE | re.DOTALL,
)
#: A print call on one line with a comment: the call's arguments and the claim.
_CLAIMED_PRINT = re.compile(r"^(?P<indent>\s*)print\((?P<args>.*)\)\s*#\s?(?P<claim>.*)$")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_TOKEN = re.compile(rf"(?P<number>{_NUMBER})(?P<truncated>\.\.\.)?|(?P<word>[A-Za-z_]\w*)|(?P<op>\.\.\.|[<>](?!=))")


class ClaimError(AssertionError):
    """A docs comment says a line prints something it does not."""


def blocks(text: str):
    """The page's python blocks as regex matches (``marker`` and ``code`` groups)."""
    return list(_FENCE.finditer(text))


def _tokens(text: str) -> list[tuple[str, str]]:
    out = []
    for m in _TOKEN.finditer(text):
        if m["number"] is not None:
            out.append(("truncated" if m["truncated"] else "number", m["number"]))
        elif m["word"] is not None:
            out.append(("word", m["word"]))
        else:
            out.append(("op", m["op"]))
    return out


def _unit(number: str) -> float:
    """One unit in the last digit shown: 0.97205 -> 1e-5, 1.1e-06 -> 1e-7, 51 -> 1."""
    mantissa, _, exponent = number.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def check_claim(printed: str, claim: str) -> None:
    """Raise :class:`ClaimError` unless ``printed`` is what ``claim`` states (rules above)."""
    got = [t for t in _tokens(printed) if t[0] != "op"]
    want = _tokens(claim)
    i = 0
    bound = None
    for kind, text in want:
        if i >= len(got):
            return  # the printed text ran out: what follows is prose
        if kind == "op":
            if text == "...":
                return
            bound = text
            continue
        got_kind, got_text = got[i]
        if kind == "word":
            if got_text != text:
                raise ClaimError(f"prints {printed!r}, the comment says {claim!r} ({text!r} != {got_text!r})")
        else:
            if got_kind != "number":
                raise ClaimError(f"prints {printed!r}, the comment says {claim!r} (no number for {text})")
            value, stated = float(got_text), float(text)
            # Half a unit of the last digit shown (a whole unit when truncated), with a
            # relative 1e-12 for the binary representation of the stated decimals.
            slack = 1e-12 * abs(stated)
            if bound == "<":
                ok = value < stated
            elif bound == ">":
                ok = value > stated
            elif kind == "truncated":
                ok = -slack <= abs(value) - abs(stated) < _unit(text) * (1.0 - 1e-9)
            else:
                ok = abs(value - stated) <= 0.5 * _unit(text) + slack
            if not ok:
                raise ClaimError(f"prints {printed!r}, the comment says {claim!r} ({got_text} vs {text})")
            bound = None
        i += 1


def _instrument(code: str, first_line: int) -> tuple[str, dict[int, str]]:
    """The block with each claimed print replaced by a checked one, and the claims by line."""
    claims: dict[int, str] = {}
    lines = code.splitlines()
    for k, line in enumerate(lines):
        m = _CLAIMED_PRINT.match(line)
        if m:
            number = first_line + k
            claims[number] = m["claim"]
            lines[k] = f"{m['indent']}__claimed_print__({number}, {m['args']})"
    return "\n".join(lines) + "\n", claims


def run_page(page: Path, with_slow: bool = False, before_block: Callable[[str], None] | None = None) -> int:
    """Run ``page``'s blocks in one namespace, checking every claimed print; return the
    number of claims checked (a claimed line that never printed is an error too).
    ``before_block`` is called with the page's text up to the end of each block before it
    runs (:mod:`docs_extras` grants there the extras the text has named)."""
    text = page.read_text()
    claims: dict[int, str] = {}
    calls: dict[int, int] = defaultdict(int)

    def claimed_print(line: int, *args, sep: str = " ", end: str = "\n", **kwargs) -> None:
        printed = sep.join(str(a) for a in args)
        print(printed, end=end, **kwargs)
        parts = [p.strip() for p in claims[line].split(";")]
        part = parts[min(calls[line], len(parts) - 1)]
        calls[line] += 1
        try:
            check_claim(printed, part)
        except ClaimError as exc:
            raise ClaimError(f"{page.name}, line {line}: {exc}") from None

    namespace: dict = {"__name__": f"docs.{page.stem}", "__claimed_print__": claimed_print}
    for block in blocks(text):
        if block["marker"] == "skip" or (block["marker"] == "slow" and not with_slow):
            continue
        if before_block is not None:
            before_block(text[: block.end("code")])
        line = text[: block.start("code")].count("\n") + 1
        code, found = _instrument(block["code"], line)
        claims.update(found)
        # Blank lines keep the traceback's line numbers those of the page.
        exec(compile("\n" * (line - 1) + code, str(page), "exec"), namespace)  # noqa: S102 -- our own pages
        silent = sorted(set(found) - set(calls))
        if silent:
            raise ClaimError(f"{page.name}: the claimed print on line {silent[0]} never ran")
    return sum(calls.values())
