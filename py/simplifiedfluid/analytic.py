"""Analytic reference results, written from the textbook formulas independently of the C++ core:
drag coefficients, the terminal velocity of a single sphere (force balance solved by bisection),
its velocity history from rest, and hindered settling (the model's own force balance and
Richardson-Zaki with Rowe's exponent)."""
import math

__all__ = ['schillerNaumannCd', 'dallavalleCd', 'diFeliceChi', 'beetstraDrag', 'dragForce', 'terminalSlip', 'diameterForReynolds', 'settlingHistory',
           'hinderedSettlingVelocity', 'roweExponent', 'richardsonZakiRowe']


def schillerNaumannCd(Re):
    return max(0.44, 24.0 / Re * (1.0 + 0.15 * Re ** 0.687))


def dallavalleCd(Re):
    return (0.63 + 4.8 / math.sqrt(Re)) ** 2


def diFeliceChi(Re):
    return 3.7 - 0.65 * math.exp(-(1.5 - math.log10(Re)) ** 2 / 2.0)


def beetstraDrag(phi, Re):
    """Beetstra, van der Hoef and Kuipers' (2007) dimensionless drag F / (3 pi mu d U_s) at solid fraction
    phi and Re = eps d |w| / nu on the superficial slip U_s = eps |w|."""
    eps = 1.0 - phi
    stokes = 10.0 * phi / eps ** 2 + eps ** 2 * (1.0 + 1.5 * math.sqrt(phi))
    return stokes + 0.413 * Re / (24.0 * eps ** 2) * (1.0 / eps + 3.0 * phi * eps + 8.4 * Re ** -0.343) \
        / (1.0 + 10.0 ** (3.0 * phi) * Re ** (-(1.0 + 4.0 * phi) / 2.0))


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
    # The two dense-suspension laws give the drag without the pressure-gradient force (model A), to
    # go with buoyancy='pressureGradient'.
    if law == 'BVK':
        return 3.0 * math.pi * rhoF * nu * d * eps * slip * beetstraDrag(1.0 - eps, eps * Re)
    if law == 'Gidaspow':
        # beta / phi: the coefficient per unit volume (Ergun up to eps = 0.8, Wen-Yu above) per solid
        # fraction, so that F = (beta / phi) V_p w also holds at phi = 0
        if eps <= 0.8:
            perSolid = 150.0 * (1.0 - eps) * rhoF * nu / (eps * d * d) + 1.75 * rhoF * slip / d
        else:
            perSolid = 0.75 * schillerNaumannCd(eps * Re) * eps * rhoF * slip / d * eps ** -2.65
        return perSolid * _sphereVolume(d) * slip
    raise ValueError(f"law: no analytic terminal velocity for {law!r}")


def _slipWhereDragIs(force, law, d, rhoF, nu, Cd, eps):
    lo, hi = 0.0, 1e-9
    while dragForce(law, hi, d, rhoF, nu, Cd, eps) < force:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if dragForce(law, mid, d, rhoF, nu, Cd, eps) < force:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _sphereVolume(d):
    return math.pi * d ** 3 / 6.0


def _buoyantWeight(d, rhoP, rhoF, g, buoyancy=True):
    return (rhoP - (rhoF if buoyancy else 0.0)) * g * _sphereVolume(d)


def terminalSlip(law, d, rhoP, rhoF, nu, g=9.81, buoyancy=True, Cd=None, eps=1.0):
    """Slip speed [m/s] at which drag balances the (buoyant, if buoyancy) weight of one sphere."""
    return _slipWhereDragIs(_buoyantWeight(d, rhoP, rhoF, g, buoyancy), law, d, rhoF, nu, Cd, eps)


def settlingHistory(law, d, rhoP, rhoF, nu, times, g=9.81, buoyancy=True, Cd=None, substeps=2000):
    """Settling speed [m/s] at each of the increasing times [s] of one sphere released from rest in
    fluid at rest: m dv/dt = buoyant weight - drag(v), integrated with classical Runge-Kutta,
    substeps steps per interval between two times (and from 0 to the first)."""
    mass = rhoP * _sphereVolume(d)
    weight = _buoyantWeight(d, rhoP, rhoF, g, buoyancy)
    accel = lambda v: (weight - math.copysign(dragForce(law, abs(v), d, rhoF, nu, Cd) if v else 0.0, v)) / mass
    v, t, speeds = 0.0, 0.0, []
    for end in times:
        h = (end - t) / substeps
        for _ in range(substeps):
            k1 = accel(v)
            k2 = accel(v + 0.5 * h * k1)
            k3 = accel(v + 0.5 * h * k2)
            k4 = accel(v + h * k3)
            v += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        t = end
        speeds.append(v)
    return speeds


def hinderedSettlingVelocity(law, d, phi, rhoP, rhoF, nu, g=9.81, Cd=None):
    """Settling speed [m/s] of a homogeneous suspension at solid fraction phi in a closed vessel,
    from the law's own force balance: drag = eps (rho_p - rho_f) g V_p (the mixture's pressure
    gradient carries the rest), at the slip v / eps that the fluid's return flow gives."""
    eps = 1.0 - phi
    return eps * _slipWhereDragIs(eps * _buoyantWeight(d, rhoP, rhoF, g), law, d, rhoF, nu, Cd, eps)


def roweExponent(ret):
    """Rowe's (1987) Richardson-Zaki exponent n = (4.7 + 0.41 Re_t^0.75) / (1 + 0.175 Re_t^0.75)."""
    return (4.7 + 0.41 * ret ** 0.75) / (1 + 0.175 * ret ** 0.75)


def richardsonZakiRowe(vSingle, d, phi, nu):
    """Richardson-Zaki hindered settling speed v_t eps^n, Rowe's n at Re_t = v_t d / nu."""
    return vSingle * (1.0 - phi) ** roweExponent(vSingle * d / nu)


def diameterForReynolds(Re, rhoP, rhoF, nu, g=9.81):
    """Sphere diameter whose Schiller-Naumann terminal Reynolds number with buoyancy is Re."""
    mu = rhoF * nu
    archimedes = 0.75 * schillerNaumannCd(Re) * Re * Re  # force balance: Ar = 3/4 C_d Re^2
    return (archimedes * mu * mu / (rhoF * (rhoP - rhoF) * g)) ** (1.0 / 3.0)
