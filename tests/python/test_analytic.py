"""The analytic references themselves, against closed forms and published values."""
import math

import pytest

from simplifiedfluid import analytic

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81


def test_settling_history_with_constant_cd_is_the_tanh_solution():
    # m dv/dt = W - k v^2 from rest: v = v_t tanh(g' t / v_t), g' = g (1 - rho_f / rho_p)
    d, Cd = 1e-3, 0.44
    vt = analytic.terminalSlip('constCd', d, RHO_P, RHO_F, NU, G, Cd=Cd)
    gEff = G * (1 - RHO_F / RHO_P)
    times = [k * 0.5 * vt / gEff for k in range(1, 9)]
    speeds = analytic.settlingHistory('constCd', d, RHO_P, RHO_F, NU, times, G, Cd=Cd)
    for t, v in zip(times, speeds):
        assert v == pytest.approx(vt * math.tanh(gEff * t / vt), rel=1e-9)


def test_settling_history_reaches_the_terminal_velocity():
    d = analytic.diameterForReynolds(50.0, RHO_P, RHO_F, NU, G)
    vt = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G)
    late = analytic.settlingHistory('SchillerNaumann', d, RHO_P, RHO_F, NU, [40 * vt / G], G)[0]
    assert late == pytest.approx(vt, rel=1e-9)


@pytest.mark.parametrize('ret, n', [(0.73, 4.414), (3.69, 3.951), (36.7, 2.996), (146, 2.625), (1e-9, 4.7), (1e12, 2.343)])
def test_rowe_exponent_matches_the_tabulated_values(ret, n):
    assert analytic.roweExponent(ret) == pytest.approx(n, abs=1.5e-3)


@pytest.mark.parametrize('phi', [0.1, 0.3])
def test_hindered_settling_of_difelice_in_the_stokes_limit_is_eps_to_one_plus_chi(phi):
    # Dallavalle's Cd tends to 23.04 / (eps Re): the balance drag = eps W gives v / v_t = eps^(1 + chi)
    d = 1e-6
    vt = analytic.terminalSlip('DiFelice', d, RHO_P, RHO_F, NU, G)
    eps = 1 - phi
    chi = analytic.diFeliceChi(eps * vt * d / NU)
    v = analytic.hinderedSettlingVelocity('DiFelice', d, phi, RHO_P, RHO_F, NU, G)
    assert v / vt == pytest.approx(eps ** (1 + chi), rel=1e-3)


def ergunPressureDrop(U, d, eps, rhoF, nu):
    phi, mu = 1 - eps, rhoF * nu
    return 150 * mu * phi ** 2 * U / (eps ** 3 * d * d) + 1.75 * rhoF * phi * U * U / (eps ** 3 * d)


def bedBalanceVelocity(law, d, eps):
    """Superficial U at which the law's drag at slip U / eps carries eps V_p (rho_p - rho_f) g, the
    share of the buoyant weight that is not the pressure-gradient force's."""
    weight = eps * math.pi * d ** 3 / 6 * (RHO_P - RHO_F) * G
    lo, hi = 0.0, 1.0
    for _ in range(200):
        U = 0.5 * (lo + hi)
        lo, hi = (U, hi) if analytic.dragForce(law, U / eps, d, RHO_F, NU, eps=eps) < weight else (lo, U)
    return U


@pytest.mark.parametrize('eps', [0.36, 0.444, 0.6, 0.8])
@pytest.mark.parametrize('U', [1e-4, 0.01, 0.3])
def test_gidaspow_in_a_packed_bed_is_ergun_with_the_pressure_gradient_force(eps, U):
    # n F = eps (-dp/dx): the drag per volume is eps times the bed's pressure drop
    d, phi = 1e-3, 1 - eps
    drop = phi / (math.pi * d ** 3 / 6) * analytic.dragForce('Gidaspow', U / eps, d, RHO_F, NU, eps=eps) / eps
    assert drop == pytest.approx(ergunPressureDrop(U, d, eps, RHO_F, NU), rel=1e-12)


@pytest.mark.parametrize('Re', [1e-3, 1.0, 100.0, 2000.0])
def test_the_dense_laws_in_clear_fluid(Re):
    # Gidaspow's Wen-Yu branch is SchillerNaumann at eps = 1; BVK is its own single-sphere fit
    d = 1e-3
    w = Re * NU / d
    sn = analytic.dragForce('SchillerNaumann', w, d, RHO_F, NU)
    assert analytic.dragForce('Gidaspow', w, d, RHO_F, NU, eps=1.0) == pytest.approx(sn, rel=1e-12)
    fit = 1 + 0.413 * Re / 24 * (1 + 8.4 * Re ** -0.343) / (1 + Re ** -0.5)
    assert analytic.dragForce('BVK', w, d, RHO_F, NU, eps=1.0) == pytest.approx(3 * math.pi * RHO_F * NU * d * w * fit, rel=1e-12)


def test_minimum_fluidisation_of_each_law_against_ergun():
    # 1 mm glass in water at eps = 0.444: Ergun's bed pressure drop equals the buoyant weight at
    # 12.28 mm/s. Gidaspow is Ergun there; BVK's Carman-Kozeny viscous term is stronger but its
    # inertial term weaker at Re_s = 11; DiFelice drags least.
    d, eps = 1e-3, 0.444
    # Ergun's quadratic a U^2 + b U = (1 - eps) (rho_p - rho_f) g, with a and b its two terms per U^2 and U
    a, b = ergunPressureDrop(1, d, eps, RHO_F, 0), ergunPressureDrop(1, d, eps, RHO_F, NU) - ergunPressureDrop(1, d, eps, RHO_F, 0)
    U = (math.sqrt(b * b + 4 * a * (1 - eps) * (RHO_P - RHO_F) * G) - b) / (2 * a)
    assert ergunPressureDrop(U, d, eps, RHO_F, NU) == pytest.approx((1 - eps) * (RHO_P - RHO_F) * G, rel=1e-12)
    assert U == pytest.approx(0.012279, rel=1e-4)
    ratios = {law: bedBalanceVelocity(law, d, eps) / U for law in ('DiFelice', 'BVK', 'Gidaspow')}
    assert ratios['Gidaspow'] == pytest.approx(1, rel=1e-12)
    assert ratios['BVK'] == pytest.approx(0.9229, abs=1e-4)
    assert ratios['DiFelice'] == pytest.approx(1.1298, abs=1e-4)
