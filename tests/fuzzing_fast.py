"""The fuzzing suite's cases drawn with Python's ``random`` (tools/fuzz.py
``--engine random``): the kinds of case of :mod:`fuzzing`, without hypothesis'
cost per case (and without its shrinking), for the longest runs."""

from __future__ import annotations

import re

from fuzzing import (BUILTINS, DATA_POOL, FLAGS, KEYWORDS, NUMBERS, OPTION_PROGRAM,
                     OPTION_VALUES, PRELUDE, PUNCT, SAMPLES, STRINGS, VARS, Case, _join,
                     _loader, data_files, tokens)


class RandomCases:
    """The same kinds of case drawn with ``random`` instead of hypothesis (no
    shrinking, a tenth of the cost per case): ``tools/fuzz.py --engine random``
    for the longest runs. ``kinds`` as in ``tools/fuzz.py``; the grammar's
    cases need hypothesis and are not among them."""

    kinds = ("structured", "samples", "data", "options")

    def __init__(self, seed):
        import random
        self.r = random.Random(seed)
        self.samples = [tokens(p.read_text()) for p in sorted(SAMPLES.glob("*.s"))]
        self.pool = KEYWORDS + PUNCT + NUMBERS + STRINGS + list(BUILTINS)[:20] + ["x", "t"]
        self.data = data_files()

    def case(self, kind):
        return getattr(self, "_" + kind)()

    # the pieces
    def _e(self, kind="real", depth=0):
        r = self.r
        if kind == "string":
            return r.choice(STRINGS + VARS["string"])
        if kind in ("track", "event"):
            return r.choice(VARS[kind])
        roll = r.random()
        if depth > 3 or roll < 0.4:
            return r.choice(NUMBERS + VARS["real"] + ["t"])
        if roll < 0.7:
            op = r.choice(["+", "-", "*", "/", "%", "^", "<", "==", "&&", "||", "!="])
            return f"({self._e('real', depth + 1)} {op} {self._e('real', depth + 1)})"
        if roll < 0.8:
            return f"{r.choice('-!')}({self._e('real', depth + 1)})"
        if roll < 0.95:
            return self._call(depth + 1)
        return r.choice(["f(x)", "g(1, 2)"])

    def _call(self, depth=0):
        name = self.r.choice(sorted(BUILTINS))
        args = []
        for k in BUILTINS[name]:
            if k == "*":
                args += [self._e("real", depth + 1) for _ in range(self.r.randint(0, 3))]
            else:
                args.append(self._e({"r": "real", "s": "string", "k": "track",
                                     "e": "event"}[k], depth + 1))
        return f"{name}({', '.join(args)})"

    def _s(self, where, depth=0):
        r = self.r
        lv = ("i" if where == "top" else "j") + str(depth)    # a loop's own counter
        if depth > 2 or r.random() < 0.6:
            choices = [lambda: f"{self._e()};", lambda: f"{self._call()};",
                       lambda: f"{r.choice(VARS['real'])} = {self._e()};",
                       lambda: f"{r.choice(VARS['string'])} = {self._e('string')};"]
            if where == "top":
                choices.append(lambda: r.choice(["play sc(2);", "play sc(n);", "play kid();"]))
            else:
                choices.append(lambda: r.choice(["stop;", "stop e;", "e = start kid();",
                                                 "start kid();", "stop f(1);", "t = t - 1;"]))
            if where == "func":
                choices.append(lambda: f"return {self._e()};")
            return r.choice(choices)()
        sub = lambda: self._s(where, depth + 1)  # noqa: E731
        choices = [lambda: f"if ({self._e()}) {sub()}",
                   lambda: f"if ({self._e()}) {sub()} else {sub()}",
                   lambda: f"for ({lv} = 0; {lv} < {self._e()}; {lv}++) {sub()}",
                   lambda: "{ " + " ".join(sub() for _ in range(r.randint(0, 3))) + " }",
                   lambda: f"while ({self._e()} && w < 50) {{ w++; {sub()} }}"]
        if where == "script":
            choices.append(lambda: f"on ({self._e()}) {sub()}")
        return r.choice(choices)()

    def _structured(self):
        r = self.r
        parts = ([self._s("func") for _ in range(r.randint(0, 3))],
                 [self._s("script") for _ in range(r.randint(0, 4))],
                 [self._s("script", 1) for _ in range(r.randint(0, 2))],
                 [self._s("top") for _ in range(r.randint(1, 6))])
        fbody, sbody, kbody, top = parts
        program = (PRELUDE +
                   "function f(real a) { " + " ".join(fbody) + " return a; }\n"
                   "function g(real a, b) { if (a > b) return \"str\"; return a - b; }\n"
                   "script kid() { " + " ".join(kbody) + " if (t > 3) stop; }\n"
                   "script sc(real m) { " + " ".join(sbody) + " if (t >= m) stop; }\n"
                   + "\n".join(top) + "\n")
        return Case(program, self.data)

    def _mutate(self, toks, pool):
        r = self.r
        toks = list(toks)
        for _ in range(r.randint(1, 4)):
            if not toks:
                toks = [r.choice(pool)]
                continue
            i, j = r.randrange(len(toks)), r.randrange(len(toks))
            op = r.randrange(6)
            if op == 0:
                del toks[i]
            elif op == 1:
                toks.insert(i, toks[i])
            elif op == 2:
                toks[i], toks[j] = toks[j], toks[i]
            elif op == 3:
                toks[i] = r.choice(pool)
            elif op == 4:
                toks.insert(i, r.choice(pool))
            else:
                del toks[min(i, j):max(i, j)]
        return toks

    def _samples(self):
        toks = self.r.choice(self.samples)
        return Case(_join(self._mutate(toks, self.pool)), self.data)

    def _data(self):
        r = self.r
        name = r.choice(sorted(self.data))
        text = self.data[name]
        how = r.randrange(4)
        if how < 2:
            toks = re.findall(r"\S+|\n", text)
            content = " ".join(self._mutate(toks, DATA_POOL)).replace(" \n ", "\n")
        elif how == 2:
            lines = text.split("\n")
            i = r.randrange(len(lines))
            pick = r.randrange(3)
            if pick == 0:
                del lines[i]
            elif pick == 1:
                lines[i:i] = [lines[i]] * 2
            else:
                lines.insert(i, r.choice(DATA_POOL))
            content = "\n".join(lines)
        else:
            raw = text.encode()
            i = r.randrange(max(1, len(raw)))
            content = (raw[:i] + r.choice([b"\x00", b"\xff", b"\xc3", b"\r", b"\t",
                                           b"\xef\xbb\xbf"]) + raw[i:]) \
                if r.random() < 0.7 else raw[:i]
        files = dict(self.data)
        files[name] = content
        if name.endswith(".shp"):
            files[f"fz_{name[:-4]}.prm"] = f"shape {name}\ncolor 1 0 0\n"
        return Case(_loader(name), files, ["--display", "vs100", "--output", "frames"])

    def _options(self):
        r = self.r
        argv = []
        for _ in range(r.randint(0, 5)):
            roll = r.random()
            if roll < 0.75:
                o = r.choice(sorted(OPTION_VALUES))
                v = r.choice(OPTION_VALUES[o])
                argv += [o, v] if r.random() < 0.5 else [f"{o}={v}"]
            elif roll < 0.9:
                argv.append(r.choice(FLAGS))
            else:
                argv.append(r.choice(["--nope", "--frame", "-x", "--budget"]))
        files = {"fz_lib.py": "def twice(x):\n    return 2 * x\n",
                 "fz_bad.py": "def broken(:\n", "notpy.txt": "hello\n"}
        return Case(OPTION_PROGRAM, files, argv, stdin="2\n")
