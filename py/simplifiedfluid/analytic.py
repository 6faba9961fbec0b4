"""Analytic reference results, written from the textbook formulas independently of the C++ core:
drag coefficients and the terminal velocity of a single sphere (force balance solved by bisection)."""
import math

__all__ = ['schillerNaumannCd', 'dallavalleCd', 'diFeliceChi', 'dragForce', 'terminalSlip', 'diameterForReynolds']


def schillerNaumannCd(Re):
    return max(0.44, 24.0 / Re * (1.0 + 0.15 * Re ** 0.687))


def dallavalleCd(Re):
    return (0.63 + 4.8 / math.sqrt(Re)) ** 2


def diFeliceChi(Re):
    return 3.7 - 0.65 * math.exp(-(1.5 - math.log10(Re)) ** 2 / 2.0)


def dragForce(law, slip, d, rhoF, nu, Cd=None, eps=1.0):
    """Magnitude of the drag [N] on a sphere of diameter d at slip speed `slip` > 0."""
    area = math.pi * d * d / 4.0
    Re = d * slip / nu
    if law == 'SchillerNaumann':
        return 0.5 * rhoF * schillerNaumannCd(Re) * area * slip * slip
    if law == 'constCd':
        return 0.5 * rhoF * Cd * area * slip * slip
    if law == 'DiFelice':
        ReEps = eps * Re
        return 0.5 * rhoF * dallavalleCd(ReEps) * area * eps ** (2.0 - diFeliceChi(ReEps)) * slip * slip
    raise ValueError(f"law: no analytic terminal velocity for {law!r}")


def terminalSlip(law, d, rhoP, rhoF, nu, g=9.81, buoyancy=True, Cd=None, eps=1.0):
    """Slip speed [m/s] at which drag balances the (buoyant, if buoyancy) weight of one sphere."""
    weight = (rhoP - (rhoF if buoyancy else 0.0)) * g * math.pi * d ** 3 / 6.0
    lo, hi = 0.0, 1e-9
    while dragForce(law, hi, d, rhoF, nu, Cd, eps) < weight:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if dragForce(law, mid, d, rhoF, nu, Cd, eps) < weight:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def diameterForReynolds(Re, rhoP, rhoF, nu, g=9.81):
    """Sphere diameter whose Schiller-Naumann terminal Reynolds number with buoyancy is Re."""
    mu = rhoF * nu
    archimedes = 0.75 * schillerNaumannCd(Re) * Re * Re  # force balance: Ar = 3/4 C_d Re^2
    return (archimedes * mu * mu / (rhoF * (rhoP - rhoF) * g)) ** (1.0 / 3.0)
