# Authoring aid for regression cases: flies the ship through waypoints and writes the input
# script (RON) that does it, by re-running the headless game after each 12-frame segment and
# steering from the ship's final position and velocity (a proportional controller on velocity).
#
#   python3 scripts/autopilot.py LEVEL OUT.inputs.ron ROUTE [PREFIX.inputs.ron SKIP]
#
# With PREFIX and SKIP it starts from the frames of PREFIX (a script this tool wrote, flown
# along the first SKIP waypoints of ROUTE) and flies the rest: a route is mended from the
# waypoint that failed without flying the good part again.
#
# ROUTE is a JSON file (the corpus keeps each case's as NAME.route.json, to fly it again when
# the physics changes) or the JSON text itself: a list of waypoints {"x", "y"} with optional "r" (how close counts, px),
# "grab": true (hold the claw), and "until": "rescued" with "count" (stay until that many are
# rescued) or "completed" (until the level is complete). Needs the release build.
import json, os, re, subprocess, sys, math
level, out, route = sys.argv[1], sys.argv[2], sys.argv[3]
route = json.load(open(route)) if os.path.isfile(route) else json.loads(route)
SEG = 12
BIN = "target/release/magmaflow"
steps = []  # (frames, mx, my, buttons, aim)
if len(sys.argv) == 6:
    line = re.compile(r"\(frames: (\d+), move: \((-?\d+), (-?\d+)\)(?:, aim: \((-?\d+), (-?\d+)\))?(?:, buttons: \[([^\]]*)\])?\)")
    for m in line.finditer(open(sys.argv[4]).read()):
        aim = (int(m[4]), int(m[5])) if m[4] else None
        buttons = [b.strip() for b in m[6].split(",")] if m[6] else []
        steps.append((int(m[1]), int(m[2]), int(m[3]), buttons, aim))
    route = route[int(sys.argv[5]):]
def script_text():
    parts = []
    for n, mx, my, buttons, aim in steps:
        b = f", buttons: [{', '.join(buttons)}]" if buttons else ""
        a = f", aim: ({aim[0]}, {aim[1]})" if aim else ""
        parts.append(f"    (frames: {n}, move: ({mx}, {my}){a}{b}),")
    return "[\n" + "\n".join(parts) + "\n]\n"
def state():
    open(out, "w").write(script_text())
    args = [BIN, "play", "--headless", "--stats-json", level]
    if steps:
        args[3:3] = ["--inputs", out]
    else:
        args[3:3] = ["--ticks", "1"]
    d = json.loads(subprocess.run(args, capture_output=True, text=True).stdout)
    ship = [e for e in d["entities"] if e["kind"] == "ship"][0]["components"]["Body"]
    return d, ship["pos"], ship["vel"]
for wp in route:
    tx, ty, until = wp["x"], wp["y"], wp.get("until")
    buttons = (["Grab"] if wp.get("grab") else []) + wp.get("buttons", [])
    aim = wp.get("aim")
    # The model is flight in air; where water holds the ship back, a segment that gets no
    # closer pushes harder next time.
    boost, last = 1.0, None
    for it in range(200):
        d, (x, y), (vx, vy) = state()
        res = d.get("result") or {}
        dx, dy = tx - x, ty - y
        dist = math.hypot(dx, dy)
        if until == "rescued" and res.get("rescued", 0) >= wp["count"]:
            break
        if until == "completed" and res.get("outcome") == "Completed":
            break
        if until is None and dist < wp.get("r", 25):
            break
        boost = min(boost * 1.5, 8.0) if last is not None and dist > last - 2 else 1.0
        last = dist
        speed = min(380.0, 2.5 * dist * boost)
        ux, uy = (dx / dist, dy / dist) if dist > 1e-3 else (0, 0)
        dvx, dvy = ux * speed, uy * speed
        ax, ay = (dvx - vx) / 0.25, (dvy - vy) / 0.25
        sx, sy = (ax + 2.2 * vx) / 900.0, (ay - 120.0 + 2.2 * vy) / 900.0
        m = math.hypot(sx, sy)
        if m > 1: sx, sy = sx / m, sy / m
        steps.append((SEG, int(round(sx * 127)), int(round(sy * 127)), buttons, aim))
    if wp.get("wait"):
        # Hover: thrust that holds the ship against gravity (the flight model's 120 px/s²).
        steps.append((wp["wait"], 0, -17, buttons, aim))
        d, (x, y), _ = state()
        res = d.get("result") or {}
    print(wp, "reached at frame", sum(s[0] for s in steps), "pos", (round(x), round(y)), "result", res, flush=True)
open(out, "w").write(script_text())
