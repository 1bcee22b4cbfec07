#!/usr/bin/env python3
"""Writes docs/img/dh-convention.svg: frames i-1 and i of the standard DH convention, the four parameters and
the CoM of link i in frame i, drawn from a 3D construction (orthographic view), so the picture is exact."""
import math
import sys

th, d, a, al = math.radians(55), 1.7, 2.4, math.radians(50)
az, el = math.radians(-30), math.radians(22)


def proj(p):
    x, y, z = p
    X = x * math.cos(az) - y * math.sin(az)
    depth = x * math.sin(az) + y * math.cos(az)
    Y = z * math.cos(el) - depth * math.sin(el)
    return 170 + 95 * X, 330 - 95 * Y


def add(p, q, s=1.0):
    return tuple(pi + s * qi for pi, qi in zip(p, q))


def cross(u, v):
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


O0, z0, x0 = (0, 0, 0), (0, 0, 1), (1, 0, 0)
H = (0, 0, d)
xi = (math.cos(th), math.sin(th), 0)
Oi = add(H, xi, a)
zi = (math.sin(th) * math.sin(al), -math.cos(th) * math.sin(al), math.cos(al))
yi = cross(zi, xi)
com = (-1.1, -0.2, -0.75)  # in frame i
C = add(add(add(Oi, xi, com[0]), yi, com[1]), zi, com[2])

out = []


def line(p, q, cls="", extra=""):
    (x1, y1), (x2, y2) = proj(p), proj(q)
    out.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" class="{cls}" {extra}/>')


def arrow(p, v, s, cls, label, dx=6, dy=-4):
    q = add(p, v, s)
    line(p, q, cls, 'marker-end="url(#head)"')
    text(q, label, dx, dy, cls)


def text(p, label, dx=0, dy=0, cls=""):
    x, y = proj(p)
    main, _, sub = label.partition("_")
    sub_svg = f'<tspan class="sub" dy="4">{sub}</tspan>' if sub else ""
    out.append(f'<text x="{x + dx:.1f}" y="{y + dy:.1f}" class="{cls}">{main}{sub_svg}</text>')


def arc(center, u, v, r, label, cls, steps=24):
    """Arc from direction u towards v (both unit, perpendicular components used) about their common normal."""
    ang = math.acos(max(-1, min(1, sum(ui * vi for ui, vi in zip(u, v)))))
    w = cross(cross(u, v), u)
    n = math.sqrt(sum(c * c for c in w))
    w = tuple(c / n for c in w)
    pts = []
    for k in range(steps + 1):
        t = ang * k / steps
        pts.append(proj(add(center, tuple(math.cos(t) * ui + math.sin(t) * wi for ui, wi in zip(u, w)), r)))
    out.append('<polyline points="' + " ".join(f"{x:.1f},{y:.1f}" for x, y in pts) + f'" class="{cls}" marker-end="url(#head)"/>')
    mid = ang / 2
    text(add(center, tuple(math.cos(mid) * ui + math.sin(mid) * wi for ui, wi in zip(u, w)), r * 1.35), label, -6, 4, cls)


# joint i's axis z_{i-1} and frame i-1
line(add(O0, z0, -0.5), add(O0, z0, 2.9), "axis")
arrow(O0, z0, 2.9, "frame", "z_i-1", 6, 4)
arrow(O0, x0, 1.3, "frame", "x_i-1")
text(O0, "O_i-1", -38, 16, "frame")
# d_i along z_{i-1}, theta_i about it
line(add(O0, (0.0, 0, 0)), H, "param")
text(add(O0, z0, d / 2), "d_i", -26, 0, "param")
line(H, add(H, x0, 1.3), "ghost")
arc(H, x0, xi, 0.9, "θ_i", "param")
# the common normal x_i: a_i, and link i drawn along it
line(H, Oi, "link")
text(add(H, xi, a / 2), "a_i", -4, 22, "param")
# frame i
line(add(Oi, zi, -0.5), add(Oi, zi, 2.2), "axis")
arrow(Oi, xi, 1.3, "frame", "x_i")
arrow(Oi, yi, 1.0, "frame", "y_i")
arrow(Oi, zi, 1.6, "frame", "z_i", 6, 4)
text(Oi, "O_i", 8, 18, "frame")
line(Oi, add(Oi, z0, 1.6), "ghost")
arc(Oi, z0, zi, 1.15, "α_i", "param")
# the CoM of link i, given in frame i
line(Oi, C, "com", 'marker-end="url(#head)"')
x, y = proj(C)
out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="5" class="comdot"/>')
text(C, "com_i", -52, 16, "com")

style = """
  .axis { stroke: #888; stroke-width: 1; stroke-dasharray: 6 4; }
  .frame { stroke: #1f4e9c; fill: #1f4e9c; stroke-width: 2; }
  .param { stroke: #b5431b; fill: #b5431b; stroke-width: 1.6; }
  polyline.param { fill: none; }
  .ghost { stroke: #b5431b; stroke-width: 1; stroke-dasharray: 3 3; }
  .link { stroke: #bbb; stroke-width: 9; stroke-linecap: round; opacity: 0.6; }
  .com { stroke: #2e7d32; fill: #2e7d32; stroke-width: 1.6; }
  .comdot { fill: #2e7d32; }
  text, text.frame, text.param, text.com { font: 15px sans-serif; stroke: none; }
  .sub { font-size: 11px; }
  .caption { font: 13px sans-serif; fill: #333; }
"""
caption = [
    "i-1Ai = Rot(z, θ_i) Trans(z, d_i) Trans(x, a_i) Rot(x, α_i): θ_i and d_i along z_i-1 (joint i),",
    "a_i and α_i along the common normal x_i. Frame i sits at the distal end of link i; com_i is in frame i.",
]
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="640" height="470" viewBox="0 0 640 470">',
       '<defs><marker id="head" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
       '<path d="M 0 0 L 10 5 L 0 10 z" fill="context-stroke"/></marker></defs>',
       f"<style>{style}</style>", '<rect width="640" height="470" fill="white"/>']
svg += out
for k, c in enumerate(caption):
    import re
    marked = re.sub(r"_(i-1|i)", lambda m: f'<tspan class="sub" dy="3">{m.group(1)}</tspan><tspan dy="-3"> </tspan>', c)
    svg.append(f'<text x="20" y="{430 + 18 * k}" class="caption">{marked}</text>')
svg.append("</svg>")
open(sys.argv[1] if len(sys.argv) > 1 else "docs/img/dh-convention.svg", "w").write("\n".join(svg) + "\n")
