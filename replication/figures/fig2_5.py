"""Figure 2.5: a distributed control system over a lossy wireless network (§2.3.1)."""

from __future__ import annotations

from . import schematic, style

__all__ = ["THESIS_CAPTION", "NOTE", "make"]


THESIS_CAPTION = "Distributed Control Systems"
NOTE = (
    "The setting of §2.3.1: sensors, plant/actuators and controller at different places; each sensor "
    "sends its measurement y_i,t in its own packet over the wireless network, where packets can be "
    "lost (arrival γ_t, Pr(γ_t = 1) = λ, (2.59)); the LQG controller is a Kalman filter (2.58)-(2.59) "
    "followed by state feedback whose command returns over the network. Dashed segments are the "
    "unreliable wireless links. We drew what the text describes; the original's layout is not known."
)


def _link(d, x0, x1, y, xa, xb, label=None):
    """A link from x0 to x1 at height y, dashed across the network (xa..xb)."""
    step = 1 if x1 > x0 else -1
    a, b = (xa, xb) if step > 0 else (xb, xa)
    d.wire((x0, y), (a, y), arrow=False, label=label, pos=0.5)
    d.wire((a, y), (b, y), arrow=False, dashed=True)
    d.wire((b, y), (x1, y))


def make(result, out_root, name: str) -> None:
    """Draw Figure 2.5 (``result`` is unused) and write it with ``style.save``."""
    d = schematic.Diagram(6.5, 2.9)
    xa, xb, y1, y2, yu = 3.2, 4.45, 2.0, 1.5, 0.75
    d.area(xa, 0.1, xb, 2.8, "grey")
    d.text((xa + xb) / 2, 2.55, "wireless\nnetwork", fs=schematic.FS - 0.5, color="0.3")
    d.text((xa + xb) / 2, 0.38, "packet loss\n" r"$\Pr(\gamma_t = 1) = \lambda$", fs=schematic.FS - 1, color="0.3")
    plant = d.block(0.85, 1.45, "Plant\nand\nactuators", w=1.2, h=1.7)
    s1 = d.block(2.35, y1, "Sensor 1", w=0.85, h=0.36)
    s2 = d.block(2.35, y2, "Sensor 2", w=0.85, h=0.36)
    d.wire((plant.e[0], y1), s1.w)
    d.wire((plant.e[0], y2), s2.w)
    d.frame(4.6, 0.22, 6.42, 2.7, label="controller (LQG)", loc="nw")
    kf = d.block(5.5, 1.75, "Kalman filter\n(2.58)-(2.59)", w=1.45, h=0.72)
    sf = d.block(5.5, yu, "State feedback", w=1.45, h=0.5)
    _link(d, s1.e[0], kf.w[0], y1, xa, xb, label=r"$y_{1,t}$")
    _link(d, s2.e[0], kf.w[0], y2, xa, xb, label=r"$y_{2,t}$")
    d.wire(kf.s, sf.n, label=r"$\hat x_t$", side="right")
    _link(d, sf.w[0], plant.e[0], yu, xa, xb)
    d.text(2.35, yu + 0.13, r"$u_t$")
    style.save(d.fig, out_root, name)
