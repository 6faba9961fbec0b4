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
