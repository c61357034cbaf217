"""Input timing per FMI 2.0: the speed set before doStep(tc, h) is the speed
at tc; held over the step, or u + u̇ (t - tc) with the derivative set by
fmi2SetRealInputDerivatives (order 1); higher orders refused."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error

from rotorbed_fmu import RPM, Slave, held, reference, vr


def angle(s):
    return s.fmu.getReal([vr("rotor_angle")])[0]


def test_the_speed_set_before_a_step_is_the_speed_at_its_start():
    """From rest at angle 0: a held speed w turns the rotor by w h; a ramp
    from u at the rate r by u h + r h²/2 (the angle integrates the speed
    exactly for a linear ramp)."""
    h, w = 1e-3, 3000 * RPM
    s = Slave().initialize()
    s.step(h, w)
    assert math.isclose(angle(s), w * h, rel_tol=1e-12)
    s.free()
    u, r = 1000 * RPM, 2e5
    s = Slave().initialize()
    s.step(h, u, r)
    assert math.isclose(angle(s), u * h + 0.5 * r * h * h, rel_tol=1e-12)
    s.free()


def test_derivative_ramp_is_the_cores_ramp_bit_for_bit():
    """The master sets at each communication point the speed the ramp
    reached and a derivative (up, down, zero); the core ramped from its
    present speed to the same end speeds gives the same bits."""
    h = 1e-3
    rates = [3000.0] * 400 + [-1500.0] * 300 + [0.0] * 100 + [500.0] * 200
    u, steps, core = 0.0, [], []
    for r in rates:
        steps.append((h, u, r))
        u = u + r * h  # the speed at the next communication point, as the FMU computes it
        core.append((h, u))
    s = Slave().initialize()
    fmu = s.run(steps)
    s.free()
    ref = reference(core)
    assert np.array_equal(fmu, ref)
    assert fmu[:, 10].max() > 0  # it rubs on the way


def test_held_input_is_the_core_stepped_at_held_speeds():
    """Speeds that jump at communication points, with mixed step sizes."""
    rng = np.random.default_rng(3)
    steps = [(float(h), float(w)) for h, w in zip(rng.choice([2.5e-4, 1e-3, 2e-3], 600),
                                                   rng.uniform(0, 6000 * RPM, 600))]
    s = Slave().initialize()
    fmu = s.run(steps)
    s.free()
    assert np.array_equal(fmu, reference(held(steps)))


def test_a_derivative_holds_until_set_again():
    """Set once, it ramps every step (the master updating only the value)
    exactly as when it is set at every step; set to 0 it holds."""
    h, r = 1e-3, 2000.0
    a, b = Slave("a").initialize(), Slave("b").initialize()
    a.fmu.setRealInputDerivatives([vr("speed")], [1], [r])
    u = 0.0
    for _ in range(200):
        ra = a.step(h, u)
        rb = b.step(h, u, r)
        assert ra == rb
        u = u + r * h
    a.fmu.setRealInputDerivatives([vr("speed")], [1], [0.0])
    assert a.step(h, u) == b.step(h, u, 0.0)
    a.free()
    b.free()


@pytest.mark.parametrize("order", [2, 3, 0, -1])
def test_other_derivative_orders_are_refused_with_a_reason(order):
    s = Slave().initialize()
    with pytest.raises(FMICallException) as e:
        s.fmu.setRealInputDerivatives([vr("speed")], [order], [1.0])
    assert e.value.status == fmi2Error
    (msg,) = s.errors()
    assert "fmi2SetRealInputDerivatives" in msg and f"order {order}" in msg and "order 1" in msg, msg
    s.fmu.reset()
    s.initialize()
    s.step(1e-3, 100.0)
    s.free()


@pytest.mark.parametrize("name,value,words", [
    ("disc1.x", 1.0, "`disc1.x` is not a continuous Real input"),
    ("speed", math.nan, "not finite"),
    ("speed", math.inf, "not finite"),
])
def test_derivatives_of_other_variables_and_bad_values_are_refused(name, value, words):
    s = Slave().initialize()
    with pytest.raises(FMICallException):
        s.fmu.setRealInputDerivatives([vr(name)], [1], [value])
    assert words in s.errors()[0], s.errors()
    s.free()


def test_a_derivative_that_would_leave_the_doubles_is_refused():
    s = Slave().initialize()
    s.fmu.setRealInputDerivatives([vr("speed")], [1], [1e308])
    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 10.0)
    assert "reaches inf" in s.errors()[0], s.errors()
    s.free()
