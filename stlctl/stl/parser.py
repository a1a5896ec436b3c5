"""STL spec strings -> typed AST (paper eq. 2, design §2 syntax).

Grammar, loosest first (``U`` is non-associative, ``->`` right-associative)::

    spec    := implies EOF
    implies := or [("->" | "implies") implies]
    or      := and (("|" | "or") and)*
    and     := until (("&" | "and") until)*
    until   := unary [("U" | "until") interval unary]
    unary   := ("!" | "not") unary | ("F" | "eventually" | "G" | "always") interval unary
             | primary
    primary := IDENT | "true" | "false" | "(" implies ")"
    interval:= "[" NUMBER "," NUMBER "]"

The parser is a recursive descent over a token list, linear in the input; nesting deeper than
:data:`MAX_DEPTH` is refused (``nesting too deep``) so that no ``RecursionError`` can escape.
With ``tau`` given, bounds are rounded inwards to multiples of ``tau`` (Assumption 1:
``a := tau*ceil(a/tau)``, ``b := tau*floor(b/tau)``) with a :class:`StlctlWarning`.
"""

from __future__ import annotations

import difflib
import math
import re
import warnings
from collections.abc import Collection
from dataclasses import dataclass

from stlctl.errors import SpecError, SpecSyntaxError, StlctlWarning
from stlctl.stl.ast import (
    Always,
    And,
    Atom,
    Const,
    Eventually,
    Formula,
    Implies,
    Interval,
    Not,
    Or,
    Until,
    fmt_time,
)

MAX_DEPTH = 64
"""Deepest nesting of parentheses and prefix operators the parser accepts."""

KEYWORDS = frozenset(
    {
        "F",
        "eventually",
        "G",
        "always",
        "U",
        "until",
        "not",
        "and",
        "or",
        "implies",
        "true",
        "false",
    }
)
"""Reserved words: never region names."""

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)?")  # team: robot.region
_NUMBER = re.compile(r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_WORD_CHAR = re.compile(r"[A-Za-z0-9_.]")
_SYMBOLS = "!&|()[],-:"
_SPACE = " \t\r\n"
_NONFINITE = frozenset({"inf", "infinity", "nan"})
_REL_TOL = 1e-9

_UNARY_TEMPORAL = {"F": "F", "eventually": "F", "G": "G", "always": "G"}
_WORD_OPS = {"not": "!", "and": "&", "or": "|", "until": "U", "implies": "->"}


_DIGITS = frozenset("0123456789")  # ASCII only: str.isdigit() admits '¹' and friends


@dataclass(frozen=True)
class Token:
    """One token: ``kind`` is ``ident``, ``num``, ``kw``, a symbol, ``->`` or ``eof``."""

    kind: str
    text: str
    pos: int


def tokenize(text: str) -> list[Token]:
    """Split a spec into tokens (maximal munch: ``F1`` and ``Goal`` are identifiers)."""
    out: list[Token] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in _SPACE:
            i += 1
            continue
        if c.isascii() and (c.isalpha() or c == "_"):
            m = _IDENT.match(text, i)
            assert m is not None
            word = m.group()
            out.append(Token("kw" if word in KEYWORDS else "ident", word, i))
            i = m.end()
            continue
        if c in _DIGITS or (c == "." and i + 1 < n and text[i + 1] in _DIGITS):
            m = _NUMBER.match(text, i)
            assert m is not None
            j = m.end()
            if j < n and _WORD_CHAR.match(text, j):
                k = j
                while k < n and _WORD_CHAR.match(text, k):
                    k += 1
                raise SpecSyntaxError(f"malformed number '{text[i:k]}'", text, i)
            out.append(Token("num", m.group(), i))
            i = j
            continue
        if c == "-" and i + 1 < n and text[i + 1] == ">":
            out.append(Token("->", "->", i))
            i += 2
            continue
        if c in _SYMBOLS:
            out.append(Token(c, c, i))
            i += 1
            continue
        shown = c if c.isprintable() else repr(c)[1:-1]
        raise SpecSyntaxError(f"unknown character '{shown}'", text, i)
    out.append(Token("eof", "", n))
    return out


def _describe(tok: Token) -> str:
    return "the end of the spec" if tok.kind == "eof" else f"'{tok.text}'"


def on_grid(x: float, tau: float, *, up: bool) -> tuple[float, bool]:
    """``x`` rounded to a multiple of ``tau`` (up or down); whether it moved (Assumption 1)."""
    q = x / tau
    r = round(q)
    if abs(q - r) <= _REL_TOL * max(1.0, abs(q)):
        return round(r * tau, 12), False
    k = math.ceil(q) if up else math.floor(q)
    return round(k * tau, 12), True


class _Parser:
    def __init__(self, text: str, regions: Collection[str] | None, tau: float | None) -> None:
        self.text = text
        self.toks = tokenize(text)
        self.i = 0
        self.depth = 0
        self.regions = regions
        self.tau = tau

    # -- token helpers ---------------------------------------------------------------------
    def peek(self) -> Token:
        return self.toks[self.i]

    def advance(self) -> Token:
        tok = self.toks[self.i]
        if tok.kind != "eof":
            self.i += 1
        return tok

    def op(self, tok: Token) -> str:
        """The operator a token stands for (word forms mapped to symbols), else ``""``."""
        if tok.kind == "kw":
            return _WORD_OPS.get(tok.text, _UNARY_TEMPORAL.get(tok.text, tok.text))
        if tok.kind in ("!", "&", "|", "->"):
            return tok.kind
        return ""

    def fail(self, message: str, tok: Token | int) -> SpecSyntaxError:
        pos = tok if isinstance(tok, int) else tok.pos
        return SpecSyntaxError(message, self.text, pos)

    def enter(self, tok: Token) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(f"nesting too deep (more than {MAX_DEPTH} levels)", tok)

    # -- grammar ---------------------------------------------------------------------------
    def parse(self) -> Formula:
        if self.peek().kind == "eof":
            raise self.fail("empty spec", 0)
        f = self.parse_implies()
        tok = self.peek()
        if tok.kind != "eof":
            if tok.kind == ")":
                raise self.fail("unexpected ')' (no matching '(')", tok)
            raise self.fail(
                f"unexpected {_describe(tok)}: expected '&', '|', '->', 'U' or the end", tok
            )
        return f

    def parse_implies(self) -> Formula:
        start = self.peek().pos
        left = self.parse_or()
        tok = self.peek()
        if self.op(tok) != "->":
            return left
        self.advance()
        self.enter(tok)
        right = self.parse_implies()  # right-associative: a -> b -> c = a -> (b -> c)
        self.depth -= 1
        return Implies(left, right, pos=start)

    def parse_or(self) -> Formula:
        start = self.peek().pos
        children = [self.parse_and()]
        while self.op(self.peek()) == "|":
            self.advance()
            children.append(self.parse_and())
        if len(children) == 1:
            return children[0]
        return Or(_flatten(children, Or), pos=start)

    def parse_and(self) -> Formula:
        start = self.peek().pos
        children = [self.parse_until()]
        while self.op(self.peek()) == "&":
            self.advance()
            children.append(self.parse_until())
        if len(children) == 1:
            return children[0]
        return And(_flatten(children, And), pos=start)

    def parse_until(self) -> Formula:
        start = self.peek().pos
        left = self.parse_unary()
        tok = self.peek()
        if self.op(tok) != "U":
            return left
        self.advance()
        interval = self.parse_interval(tok)
        right = self.parse_unary()
        again = self.peek()
        if self.op(again) == "U":
            raise self.fail(
                f"'{again.text}' is not associative: add parentheses, "
                f"e.g. '(a U[..] b) U[..] c' or 'a U[..] (b U[..] c)'",
                again,
            )
        return Until(interval, left, right, pos=start)

    def parse_unary(self) -> Formula:
        tok = self.peek()
        op = self.op(tok)
        if op == "!":
            self.advance()
            self.enter(tok)
            child = self.parse_unary()
            self.depth -= 1
            return Not(child, pos=tok.pos)
        if op in ("F", "G") and tok.kind == "kw":
            self.advance()
            interval = self.parse_interval(tok)
            self.enter(tok)
            child = self.parse_unary()
            self.depth -= 1
            node = Eventually if op == "F" else Always
            return node(interval, child, pos=tok.pos)
        return self.parse_primary()

    def parse_primary(self) -> Formula:
        tok = self.peek()
        if tok.kind == "(":
            self.advance()
            self.enter(tok)
            f = self.parse_implies()
            self.depth -= 1
            close = self.peek()
            if close.kind != ")":
                raise self.fail(
                    f"expected ')' to close the '(' at column {tok.pos + 1}, "
                    f"got {_describe(close)}",
                    close,
                )
            self.advance()
            return f
        if tok.kind == "ident":
            self.advance()
            self.check_region(tok)
            return Atom(tok.text, pos=tok.pos)
        if tok.kind == "kw" and tok.text in ("true", "false"):
            self.advance()
            return Const(tok.text == "true", pos=tok.pos)
        prev = self.toks[self.i - 1] if self.i > 0 else None
        after = f" after '{prev.text}'" if prev is not None else ""
        if tok.kind == "eof":
            raise self.fail(f"expected a formula{after}, got the end of the spec", tok)
        if tok.kind == ")":
            raise self.fail(f"unexpected ')': expected a formula{after}", tok)
        if tok.kind == "num":
            raise self.fail(f"unexpected number '{tok.text}': expected a formula", tok)
        raise self.fail(f"unexpected {_describe(tok)}: expected a formula{after}", tok)

    def parse_interval(self, op_tok: Token) -> Interval:
        open_tok = self.peek()
        if open_tok.kind != "[":
            raise self.fail(
                f"expected an interval [a,b] after '{op_tok.text}', got {_describe(open_tok)}",
                open_tok,
            )
        self.advance()
        a, a_tok = self.parse_bound()
        comma = self.peek()
        if comma.kind == ":":
            nxt = self.toks[self.i + 1]
            b_text = nxt.text if nxt.kind == "num" else "b"
            raise self.fail(
                f"write [{a_tok.text},{b_text}]: interval bounds are separated by ',' "
                f"(not ':' as in rtamt)",
                comma,
            )
        if comma.kind != ",":
            raise self.fail(f"expected ',' between the bounds, got {_describe(comma)}", comma)
        self.advance()
        b, _ = self.parse_bound()
        close = self.peek()
        if close.kind != "]":
            raise self.fail(f"expected ']', got {_describe(close)}", close)
        self.advance()
        if a > b:
            raise self.fail(
                f"interval lower bound {fmt_time(a)} > upper bound {fmt_time(b)}", a_tok
            )
        if self.tau is None:
            return Interval(a, b)
        return self.round_interval(a, b, op_tok, open_tok)

    def parse_bound(self) -> tuple[float, Token]:
        tok = self.peek()
        if tok.kind == "-":
            raise self.fail("negative time bound", tok)
        if tok.kind in ("ident", "kw") and tok.text.lower() in _NONFINITE:
            raise self.fail(f"numbers must be finite, got '{tok.text}'", tok)
        if tok.kind != "num":
            raise self.fail(f"expected a number, got {_describe(tok)}", tok)
        self.advance()
        value = float(tok.text)
        if not math.isfinite(value):
            raise self.fail(f"numbers must be finite, got '{tok.text}'", tok)
        return value, tok

    def round_interval(self, a: float, b: float, op_tok: Token, open_tok: Token) -> Interval:
        """Assumption 1: bounds rounded inwards to multiples of tau, warning when they move."""
        assert self.tau is not None
        tau = self.tau
        a2, moved_a = on_grid(a, tau, up=True)
        b2, moved_b = on_grid(b, tau, up=False)
        old = f"[{fmt_time(a)},{fmt_time(b)}]"
        if a2 > b2:
            raise SpecError(
                f"interval {old} of '{op_tok.text}' contains no multiple of tau = "
                f"{fmt_time(tau)} (Assumption 1)",
                self.text,
                open_tok.pos,
            )
        if moved_a or moved_b:
            warnings.warn(
                f"interval {old} of '{op_tok.text}' at column {open_tok.pos + 1} rounded to "
                f"[{fmt_time(a2)},{fmt_time(b2)}]: bounds must be multiples of tau = "
                f"{fmt_time(tau)} (Assumption 1)",
                StlctlWarning,
                stacklevel=4,
            )
        return Interval(a2, b2)

    def check_region(self, tok: Token) -> None:
        if self.regions is None or tok.text in self.regions:
            return
        known = sorted(self.regions)
        close = difflib.get_close_matches(tok.text, known, n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        listed = ", ".join(known) if known else "none"
        raise SpecError(
            f"unknown region '{tok.text}'{hint} (regions: {listed})", self.text, tok.pos
        )


def _flatten(children: list[Formula], kind: type[And] | type[Or]) -> tuple[Formula, ...]:
    out: list[Formula] = []
    for c in children:
        if isinstance(c, kind):
            out.extend(c.children)
        else:
            out.append(c)
    return tuple(out)


def parse(
    text: str, *, regions: Collection[str] | None = None, tau: float | None = None
) -> Formula:
    """Parse an STL spec (design §2) into a typed AST (eq. 2) with source positions.

    ``regions``: the known region names (unknown atoms raise :class:`SpecError` with a
    did-you-mean).  ``tau``: the sampling period for Assumption 1 rounding.  Raises
    :class:`SpecSyntaxError` (with the offending offset) or :class:`SpecError`, nothing else.
    """
    if not isinstance(text, str):
        raise SpecError(f"the spec must be a string, got {type(text).__name__}")
    if tau is not None and not (math.isfinite(tau) and tau > 0):
        raise SpecError(f"tau must be a positive finite number, got {tau!r}")
    return _Parser(text, regions, tau).parse()


__all__ = ["KEYWORDS", "MAX_DEPTH", "Token", "on_grid", "parse", "tokenize"]
