"""Figure 1.5: the observer-based (sensorless) switched reluctance motor drive (§1.5.1)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Block Diagram of the Observer Based Motor Drive"
NOTE = (
    "The drive of §1.5.1 (after its reference [7]): the controller's commutation logic switches the "
    "power converter that feeds the SRM phases, the SRM drives the hydraulic brake actuator (load "
    "torque T_L in (1.5)), and the sliding mode observer (1.7)-(1.8), fed by the measured phase "
    "voltages v_n and currents i_n, returns the position and velocity estimates used for "
    "commutation and velocity feedback. The text only lists these parts, so we drew what it "
    "describes; the arrangement of the original is not known."
)


def make(result, out_root, name: str) -> None:
    """Draw Figure 1.5 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.7)
    yt, yo = 2.0, 0.65
    ctl = d.block(1.3, yt, "Controller\n(commutation,\nconduction angles)", w=1.3, h=0.78)
    conv = d.block(2.95, yt, "Power\nconverter", w=0.95, h=0.6)
    srm = d.block(4.35, yt, "SRM", w=0.75, h=0.6)
    load = d.block(5.75, yt, "Hydraulic brake\nactuator\n" r"(load $T_L$)", w=1.1, h=0.78)
    obs = d.block(3.35, yo, "Sliding mode observer (1.7)-(1.8)\nSRM model in parallel with the machine", w=2.75, h=0.58)
    m = d.dot(3.7, yt)
    d.wire((0.1, yt), ctl.w, label="command", pos=0.45)
    d.wire(ctl.e, conv.w, label="gates", pos=0.5)
    d.wire(conv.e, m.c, arrow=False)
    d.wire(m.c, srm.w, label=r"$v_n$", pos=0.45)
    d.wire(srm.e, load.w, arrow=False, label="shaft", pos=0.5)
    d.wire(m.c, (m.x, obs.n[1]), label=r"measured $v_n,\ i_n$", side="right", pos=0.45)
    d.wire(obs.w, (ctl.x, yo), ctl.s, label=r"$\hat\theta,\ \hat\omega$", seg=1, side="right", pos=0.5)
    style.save(d.fig, out_root, name)
