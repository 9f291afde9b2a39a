#!/usr/bin/env python3
# Derives the coefficients of float's exact Smith Lambda for Beckmann (brdf/beckmann.hpp,
# beckmann_lambda_exact_ratio_a, and its GLSL twin): Lambda(a) = exp(-a^2) h(a) / (2 sqrt(pi) a)
# with h(a) = 1 - sqrt(pi) a erfcx(a), erfcx(a) = exp(a^2) erfc(a), exactly (Heitz 2014, eq. 69,
# rearranged), and h approximated by P(a) / Q(a), P of degree 4 and Q of degree 6 (h ~ 1 / (2 a^2)
# as a -> inf), P(0) = Q(0) = 1, minimising the largest relative error of h on [0, 9.5] (beyond,
# exp(-a^2) is below float's smallest normal). Method: Sanathanan-Koerner iteration of a linearised
# least-squares fit, with Lawson's reweighting towards the minimax solution, in 40-digit arithmetic
# (mpmath, Debian's python3-mpmath). Not part of the build; run it to check or to change the degrees:
#   python3 scripts/fit-beckmann-lambda.py [deg_p deg_q]    (about 2 minutes for 4 6)
# Output for 4 6: largest relative error of h 4.15e-9 (4.6e-8 with the coefficients rounded to
# float); every coefficient positive, so Horner's rule in float cannot cancel for a >= 0.
import sys

import mpmath as mp

mp.mp.dps = 40
deg_p = int(sys.argv[1]) if len(sys.argv) > 1 else 4
deg_q = int(sys.argv[2]) if len(sys.argv) > 2 else 6
top = mp.mpf("9.5")


def h(a):
    return 1 - mp.sqrt(mp.pi) * a * mp.exp(a * a) * mp.erfc(a) if a > 0 else mp.mpf(1)


def horner(c, x):
    r = mp.mpf(0)
    for cc in reversed(c):
        r = r * x + cc
    return r


n = 600  # Chebyshev nodes on [0, top]
xs = [top * (1 - mp.cos(mp.pi * (i + mp.mpf(1) / 2) / n)) / 2 for i in range(n)]
hs = [h(x) for x in xs]
lawson = [mp.mpf(1)] * n
q_old = [mp.mpf(1)] * n
for it in range(40):
    rows, rhs = [], []
    for i, x in enumerate(xs):
        s = mp.sqrt(lawson[i]) / (hs[i] * q_old[i])  # relative error, linearised by Q's last value
        rows.append([s * x**k for k in range(1, deg_p + 1)] +
                    [-s * hs[i] * x**k for k in range(1, deg_q + 1)])
        rhs.append(s * (hs[i] - 1))
    sol, _ = mp.qr_solve(mp.matrix(rows), mp.matrix(rhs))
    p = [mp.mpf(1)] + [sol[k] for k in range(deg_p)]
    q = [mp.mpf(1)] + [sol[deg_p + k] for k in range(deg_q)]
    err = []
    for i, x in enumerate(xs):
        q_old[i] = horner(q, x)
        err.append(abs(horner(p, x) / q_old[i] - hs[i]) / hs[i])
    total = sum(lawson[i] * err[i] for i in range(n))
    lawson = [lawson[i] * err[i] / total * n for i in range(n)]
worst = max(abs(horner(p, x) / horner(q, x) / h(x) - 1) for x in (top * i / 4000 for i in range(4001)))
print("largest relative error of h on [0, %s]: %s" % (top, mp.nstr(worst, 4)))
print("p:", ", ".join(mp.nstr(c, 17) for c in p))
print("q:", ", ".join(mp.nstr(c, 17) for c in q))
