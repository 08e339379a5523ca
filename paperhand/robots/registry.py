"""Robots a task may name in ``robot:``, with a one-line description each."""

ROBOTS: dict[str, str] = {
    "senoo-hand": (
        "high-speed three-fingered hand, 10 DOF (Senoo et al. 2024), for sheet separation"
    ),
    "dual-arm": "dual-arm XYZ sliders + wrists, two-fingered 7-DOF hand and three-fingered hand "
    "(Namiki & Yokosawa 2021), for origami",
}
