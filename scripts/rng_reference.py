#!/usr/bin/env python3
"""Independent check of odamot::Rng's pinned reference draws.

Recomputes the draws pinned in modules/common/tests/random_test.cpp (between
the "rng_reference: begin" and "end" lines) from the generator's definition:
SplitMix64 seeding and xoshiro256** in Python integers, uniform() exactly,
and normal()'s polar method with u, v and s in IEEE doubles (Python floats,
the same correctly rounded operations as the C++) but log, division, sqrt and
the products in 50-digit decimal arithmetic. Integers and uniforms must be
equal; every normal must be within 4 units in the last place of the
50-digit value (the C++ rounds five times and approximates log to ~2e-16).

  scripts/rng_reference.py --check modules/common/tests/random_test.cpp
"""
import argparse
import decimal
import math
import re
import sys

MASK = (1 << 64) - 1
decimal.getcontext().prec = 50


def splitmix64(state):
    state = (state + 0x9E3779B97F4A7C15) & MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return state, z ^ (z >> 31)


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


class Rng:
    def __init__(self, seed):
        self.s = []
        x = seed
        for _ in range(4):
            x, z = splitmix64(x)
            self.s.append(z)
        self.spare = None

    @staticmethod
    def for_stream(seed, a, b=0):
        _, h1 = splitmix64(seed)
        h1 ^= a
        _, h2 = splitmix64(h1)
        h2 ^= b
        _, h3 = splitmix64(h2)
        return Rng(h3)

    def next(self):
        s = self.s
        result = (rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return result

    def uniform(self):
        return float(self.next() >> 11) * 2.0 ** -53  # exact

    def normal(self):
        """The exact polar-method value (decimal) for the draws the C++ makes."""
        if self.spare is not None:
            value, self.spare = self.spare, None
            return value
        while True:
            u = 2.0 * self.uniform() - 1.0
            v = 2.0 * self.uniform() - 1.0
            s = u * u + v * v
            if 0.0 < s < 1.0:
                break
        ds = decimal.Decimal(s)
        scale = (decimal.Decimal(-2) * ds.ln() / ds).sqrt()
        self.spare = decimal.Decimal(v) * scale
        return decimal.Decimal(u) * scale


def pinned(path):
    text = open(path).read()
    block = re.search(r"rng_reference: begin(.*?)rng_reference: end", text, re.S)
    if not block:
        sys.exit(f"{path}: no 'rng_reference: begin' ... 'end' block")
    arrays = {}
    for kind, name, body in re.findall(r"constexpr (uint64_t|double) (\w+)\[\] = \{([^}]*)\};", block.group(1)):
        items = [x.strip() for x in body.replace("\n", " ").split(",") if x.strip()]
        arrays[name] = [int(x.rstrip("ULul")) for x in items] if kind == "uint64_t" else [float.fromhex(x) for x in items]
    return arrays


def ulps(value, exact):
    return abs(decimal.Decimal(value) - exact) / decimal.Decimal(math.ulp(float(exact)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", required=True, help="random_test.cpp with the pinned block")
    args = ap.parse_args()
    arrays = pinned(args.check)
    failures = 0

    def expect(name, got, want, what):
        nonlocal failures
        if got != want:
            print(f"FAIL {name}: {what}: pinned {got}, recomputed {want}")
            failures += 1

    # Rng(42): four next(), then two uniform().
    r = Rng(42)
    for i, x in enumerate(arrays["kNext42"]):
        expect("kNext42", x, r.next(), f"draw {i}")
    for i, x in enumerate(arrays["kUniform42"]):
        expect("kUniform42", x, r.uniform(), f"draw {i}")
    worst = 0
    for name, stream in (("kNormal123", Rng.for_stream(1, 2, 3)), ("kNormalParticles", Rng.for_stream(7, 123, 201))):
        for i, x in enumerate(arrays[name]):
            exact = stream.normal()
            d = ulps(x, exact)
            worst = max(worst, d)
            if d > 4:
                print(f"FAIL {name}: draw {i}: pinned {x!r}, 50-digit value {exact:.20e} ({d:.2f} ulp away)")
                failures += 1
    count = sum(len(v) for v in arrays.values())
    print(f"{count} pinned draws checked; normals within {worst:.2f} ulp of the 50-digit values")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
