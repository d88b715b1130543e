"""The typed controller wrappers: each is twip.Controller(type, ...) of one kind, with that
kind's own keys first as positional arguments and messages naming the wrapper."""
from . import _twip


def _keys(own, keys):
    """The wrapper's own arguments (None = the kind's default) and the other keys."""
    merged = {k: v for k, v in own.items() if v is not None}
    merged.update(keys)
    return merged


def LQR(Q=None, R=None, **keys):
    """Kind lqr: u = -K e, K from the continuous LQR. Q: 6 state weights (>= 0) or a diagonal
    6x6 matrix; R: 2 input weights (> 0) or a diagonal 2x2; defaults Bryson's rule. Other keys
    as twip.Controller (control_dt, saturation, design_model, design_point, reference, label)."""
    return _twip._make_controller("lqr", _keys({"Q": Q, "R": R}, keys), "twip.LQR")


def PolePlacement(balance_poles=None, heading_poles=None, **keys):
    """Kind pp: placement "decoupled" (4 balance + 2 heading poles, the default) or "slicot"
    (poles: 6). Other keys as twip.Controller."""
    own = {"balance_poles": balance_poles, "heading_poles": heading_poles}
    return _twip._make_controller("pp", _keys(own, keys), "twip.PolePlacement")


def PISMC(**keys):
    """Kind pismc: eta, boundary_layer, C (2x6), balance_poles, heading_poles, anti_windup.
    control_dt defaults to 1 ms unless boundary_layer > 0 (as the CLI: sgn switching needs a
    sampled law; a boundary layer makes the continuous one smooth)."""
    if keys.get("control_dt") is None:
        keys["control_dt"] = 0.0 if (keys.get("boundary_layer") or 0) > 0 else 0.001
    return _twip._make_controller("pismc", keys, "twip.PISMC")


def Gains(K, **keys):
    """Kind gains: u = -K e with a given 2x6 K (rows V_R, V_L). Other keys as twip.Controller."""
    return _twip._make_controller("gains", _keys({"K": K}, keys), "twip.Gains")


# The typed wrapper of each kind that has one (tests check each goes through twip.Controller).
TYPED_WRAPPERS = {"lqr": LQR, "pp": PolePlacement, "pismc": PISMC, "gains": Gains}
