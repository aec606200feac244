# Generates clips/track.json and clips/split4.json (deterministic: the same files on every run). Pure Python.
# Usage: python3 scripts/gen_track.py
import json, math, os, random

random.seed(7)
Z = 0.05  # track surface height above the ground plane

ctrl = [(0,-40),(0,0),(0,40),(6,78),(28,106),(62,116),(94,100),(108,68),(102,34),(116,2),
        (140,-28),(134,-68),(100,-92),(56,-90),(22,-76)]
ctrl = [(x - 55.0, y) for x, y in ctrl]  # centre the loop roughly on the origin

def cr_segment(p0, p1, p2, p3):
    d01 = math.dist(p0, p1) ** 0.5; d12 = math.dist(p1, p2) ** 0.5; d23 = math.dist(p2, p3) ** 0.5
    m1 = [d12 * ((p1[i]-p0[i])/d01 - (p2[i]-p0[i])/(d01+d12) + (p2[i]-p1[i])/d12) for i in range(2)]
    m2 = [d12 * ((p2[i]-p1[i])/d12 - (p3[i]-p1[i])/(d12+d23) + (p3[i]-p2[i])/d23) for i in range(2)]
    def f(u):
        h00 = 2*u**3 - 3*u**2 + 1; h10 = u**3 - 2*u**2 + u; h01 = -2*u**3 + 3*u**2; h11 = u**3 - u**2
        return tuple(h00*p1[i] + h10*m1[i] + h01*p2[i] + h11*m2[i] for i in range(2))
    return f

n = len(ctrl)
dense = []  # (s, x, y)
s = 0.0
prev = None
for i in range(n):
    f = cr_segment(ctrl[(i-1) % n], ctrl[i], ctrl[(i+1) % n], ctrl[(i+2) % n])
    for j in range(400):
        p = f(j / 400)
        if prev is not None: s += math.dist(prev, p)
        dense.append((s, p[0], p[1])); prev = p
s += math.dist(prev, ctrl[0])
LENGTH = s

def at(sq):
    sq %= LENGTH
    lo, hi = 0, len(dense) - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if dense[mid][0] <= sq: lo = mid
        else: hi = mid - 1
    a = dense[lo]; b = dense[(lo + 1) % len(dense)]
    sb = b[0] if lo + 1 < len(dense) else LENGTH
    w = (sq - a[0]) / max(1e-9, sb - a[0])
    x = a[1] + w * (b[1] - a[1]); y = a[2] + w * (b[2] - a[2])
    tx, ty = b[1] - a[1], b[2] - a[2]; tn = math.hypot(tx, ty)
    return x, y, tx / tn, ty / tn

def min_radius():
    r = 1e9
    for k in range(0, len(dense), 10):
        s0 = dense[k][0]
        _, _, ax, ay = at(s0 - 2); _, _, bx, by = at(s0 + 2)
        ang = abs(math.atan2(ax*by - ay*bx, ax*bx + ay*by))
        if ang > 1e-9: r = min(r, 4 / ang)
    return r

def dist_to_track(x, y):
    return min(math.hypot(x - d[1], y - d[2]) for d in dense[::8])

def yaw_of(tx, ty):  # local +y along (tx, ty)
    return math.degrees(math.atan2(-tx, ty))

def r3(v): return [round(c, 3) for c in v]

materials = [
  {"name": "grass", "albedo": {"kind": "noise", "colors": [[0.05, 0.16, 0.03], [0.16, 0.32, 0.07]], "period": 6, "octaves": 5, "seed": 1}},
  {"name": "asphalt", "albedo": {"kind": "noise", "colors": [[0.06, 0.06, 0.065], [0.22, 0.22, 0.23]], "period": 1.5, "octaves": 4, "seed": 2}, "specular": 0.05, "shininess": 8},
  {"name": "barrier", "albedo": {"kind": "stripes", "colors": [[0.75, 0.05, 0.04], [0.8, 0.8, 0.78]], "period": 1.5, "axis": "u"}},
  {"name": "concrete", "albedo": {"kind": "noise", "colors": [[0.35, 0.34, 0.32], [0.6, 0.58, 0.55]], "period": 2, "octaves": 4, "seed": 3}},
  {"name": "tunnel", "albedo": {"kind": "checker", "colors": [[0.45, 0.43, 0.4], [0.62, 0.6, 0.56]], "period": 1}},
  {"name": "bark", "albedo": {"kind": "stripes", "colors": [[0.18, 0.1, 0.05], [0.28, 0.17, 0.09]], "period": 0.15, "axis": "u"}},
  {"name": "leaves", "albedo": {"kind": "noise", "colors": [[0.03, 0.12, 0.02], [0.12, 0.3, 0.05]], "period": 1.2, "octaves": 3, "seed": 4}},
  {"name": "building_a", "albedo": {"kind": "checker", "colors": [[0.55, 0.5, 0.42], [0.2, 0.24, 0.3]], "period": 1.5}},
  {"name": "building_b", "albedo": {"kind": "checker", "colors": [[0.7, 0.7, 0.72], [0.15, 0.18, 0.22]], "period": 2}},
  {"name": "building_c", "albedo": {"kind": "stripes", "colors": [[0.6, 0.35, 0.25], [0.4, 0.22, 0.16]], "period": 0.8, "axis": "v"}},
  {"name": "grandstand", "albedo": {"kind": "stripes", "colors": [[0.2, 0.3, 0.6], [0.75, 0.75, 0.75]], "period": 1, "axis": "v"}},
  {"name": "car_red", "albedo": {"kind": "stripes", "colors": [[0.7, 0.04, 0.03], [0.85, 0.85, 0.85]], "period": 0.5, "axis": "u"}, "specular": 0.4, "shininess": 64, "reflective": 0.1},
  {"name": "car_blue", "albedo": {"kind": "stripes", "colors": [[0.04, 0.12, 0.6], [0.85, 0.85, 0.85]], "period": 0.5, "axis": "u"}, "specular": 0.4, "shininess": 64, "reflective": 0.1},
  {"name": "car_yellow", "albedo": {"kind": "checker", "colors": [[0.8, 0.6, 0.04], [0.1, 0.1, 0.1]], "period": 0.4}, "specular": 0.4, "shininess": 64, "reflective": 0.1},
  {"name": "lamp", "albedo": [0.9, 0.9, 0.85], "emissive": [40.0, 36.0, 28.0]},
  {"name": "car_green", "albedo": {"kind": "stripes", "colors": [[0.05, 0.45, 0.12], [0.85, 0.85, 0.85]], "period": 0.5, "axis": "v"}, "specular": 0.4, "shininess": 64, "reflective": 0.1},
]

TRACK_W = 12.0
BARRIER_OFF = 7.0
splines = [{"name": "track", "closed": True, "points": [r3((x, y, Z)) for x, y in ctrl]}]

instances = [
  {"name": "ground", "primitive": {"type": "plane", "size": [1200, 1200], "cellSize": 20}, "material": "grass"},
  {"name": "track", "primitive": {"type": "ribbon", "spline": "track", "width": TRACK_W, "segmentLength": 2}, "material": "asphalt"},
  {"name": "barrier_left", "primitive": {"type": "wall", "spline": "track", "offset": -BARRIER_OFF, "width": 0.4, "height": 0.9}, "material": "barrier"},
  {"name": "barrier_right", "primitive": {"type": "wall", "spline": "track", "offset": BARRIER_OFF, "width": 0.4, "height": 0.9}, "material": "barrier"},
]
obstacles = []  # (x, y, radius) footprints of placed things, for tree placement

def place_box(name, mat, s0, lateral, size, z0, yaw_extra=0.0):
    x, y, tx, ty = at(s0)
    rx, ry = ty, -tx
    cx, cy = x + lateral * rx, y + lateral * ry
    instances.append({"name": name, "primitive": {"type": "box", "size": r3(size)}, "material": mat,
                      "transform": {"translate": r3((cx, cy, z0 + size[2] / 2)), "rotate": {"yaw": round(yaw_of(tx, ty) + yaw_extra, 3)}}})
    obstacles.append((cx, cy, 0.5 * math.hypot(size[0], size[1])))

# Overpass: a bridge deck across the track on the main straight, on pillars and abutments.
S_OVER = 92.0
DECK_Z = 6.0
place_box("overpass_deck", "concrete", S_OVER, 0.0, (40, 9, 0.9), DECK_Z)
place_box("overpass_rail_a", "concrete", S_OVER, 0.0, (40, 0.3, 1.0), DECK_Z + 0.9, 0)
instances[-1]["transform"]["translate"] = r3([a + b for a, b in zip(instances[-1]["transform"]["translate"], [0, 0, 0])])
for side in (-1, 1):
    place_box(f"overpass_pillar_{'l' if side < 0 else 'r'}", "concrete", S_OVER, side * 10.5, (1.2, 6, DECK_Z), 0)
    place_box(f"overpass_abutment_{'l' if side < 0 else 'r'}", "concrete", S_OVER, side * 23.0, (6, 11, DECK_Z + 0.9), 0)
# Second rail: shift the first one's copy to the other deck edge.
x, y, tx, ty = at(S_OVER)
for k, name in ((-1, "overpass_rail_a"), (1, "overpass_rail_b")):
    if name == "overpass_rail_b":
        instances.append(json.loads(json.dumps(next(i for i in instances if i["name"] == "overpass_rail_a"))))
        instances[-1]["name"] = name
    inst = next(i for i in instances if i["name"] == name)
    inst["transform"]["translate"] = r3((x + k * 4.3 * tx, y + k * 4.3 * ty, DECK_Z + 0.9 + 0.5))

# Tunnel: side walls and a roof along an open piece of the track.
S_TUN0, S_TUN1 = 330.0, 378.0
tpts = []
sq = S_TUN0
while sq <= S_TUN1 + 1e-9:
    px, py, _, _ = at(sq); tpts.append(r3((px, py, Z))); sq += 6.0
splines.append({"name": "tunnel", "closed": False, "points": tpts})
instances += [
  {"name": "tunnel_wall_left", "primitive": {"type": "wall", "spline": "tunnel", "offset": -9.0, "width": 1.0, "height": 6.5}, "material": "tunnel"},
  {"name": "tunnel_wall_right", "primitive": {"type": "wall", "spline": "tunnel", "offset": 9.0, "width": 1.0, "height": 6.5}, "material": "tunnel"},
  {"name": "tunnel_roof", "primitive": {"type": "wall", "spline": "tunnel", "offset": 0.0, "width": 19.0, "height": 0.8}, "material": "concrete",
   "transform": {"translate": [0, 0, 6.5]}},
]
for sq in range(int(S_TUN0), int(S_TUN1), 4):
    px, py, _, _ = at(sq); obstacles.append((px, py, 11))

# Grandstand beside the start straight, buildings around.
place_box("grandstand", "grandstand", 30.0, -17.0, (8, 56, 7), 0)
place_box("grandstand_roof", "concrete", 30.0, -17.5, (10, 58, 0.5), 9.0)
for k, sq in enumerate((18.0, 42.0)):
    place_box(f"grandstand_post_{k}", "concrete", sq, -21.5, (0.5, 0.5, 9.0), 0)
mats = ["building_a", "building_b", "building_c"]
nb = 0
tries = 0
while nb < 14 and tries < 2000:
    tries += 1
    bx, by = random.uniform(-190, 190), random.uniform(-190, 190)
    sx, sy, sz = random.uniform(8, 22), random.uniform(8, 22), random.uniform(5, 24)
    r = 0.5 * math.hypot(sx, sy)
    if dist_to_track(bx, by) < r + 16: continue
    if any(math.hypot(bx - ox, by - oy) < r + orr + 4 for ox, oy, orr in obstacles): continue
    instances.append({"name": f"building_{nb}", "primitive": {"type": "box", "size": r3((sx, sy, sz))}, "material": mats[nb % 3],
                      "transform": {"translate": r3((bx, by, sz / 2)), "rotate": {"yaw": round(random.uniform(0, 90), 1)}}})
    obstacles.append((bx, by, r)); nb += 1

# Trees: cylinder trunks and sphere crowns, kept off the track and out of buildings.
nt = 0
tries = 0
while nt < 80 and tries < 5000:
    tries += 1
    near = nt < 50  # the first ones line the track
    if near:
        sq = random.uniform(0, LENGTH); x, y, tx, ty = at(sq)
        lat = random.choice((-1, 1)) * random.uniform(12, 30)
        bx, by = x + lat * ty, y - lat * tx
    else:
        bx, by = random.uniform(-220, 220), random.uniform(-220, 220)
    crown = random.uniform(1.6, 2.6); trunk = random.uniform(2.2, 3.5)
    if dist_to_track(bx, by) < crown + 9: continue
    if any(math.hypot(bx - ox, by - oy) < crown + orr + 1 for ox, oy, orr in obstacles): continue
    instances.append({"name": f"tree_{nt}_trunk", "primitive": {"type": "cylinder", "radius": 0.25, "height": round(trunk, 2), "segments": 8},
                      "material": "bark", "transform": {"translate": r3((bx, by, trunk / 2))}})
    instances.append({"name": f"tree_{nt}_crown", "primitive": {"type": "sphere", "radius": round(crown, 2), "segments": 12},
                      "material": "leaves", "transform": {"translate": r3((bx, by, trunk + 0.7 * crown))}})
    obstacles.append((bx, by, crown)); nt += 1

# Four cars driving along the track: the camera chases car_red.
cars = [("car_red", "car_red", 20.0, -2.5, 24.0), ("car_blue", "car_blue", 32.0, 2.5, 26.0),
        ("car_yellow", "car_yellow", 45.0, -2.5, 25.0), ("car_green", "car_green", 60.0, 2.5, 22.0)]
for name, mat, s0, lat, v in cars:
    instances.append({"name": name, "primitive": {"type": "car", "length": 4.4, "width": 1.9, "height": 1.3, "wheelRadius": 0.34},
                      "material": mat, "animation": {"follow": "track", "speed": v, "start": s0, "lateral": lat}})

# Floodlights under the grandstand roof's front edge: emissive spheres, the scene's bloom sources.
for k, sq in enumerate((10.0, 22.0, 34.0, 46.0)):
    x, y, tx, ty = at(sq)
    instances.append({"name": f"floodlight_{k}", "primitive": {"type": "sphere", "radius": 0.35, "segments": 12}, "material": "lamp",
                      "transform": {"translate": r3((x - 12.8 * ty, y + 12.8 * tx, 8.4))}})
# Light probes: irradiance volumes along the track (boxes rotated to the track's heading). Boxes on
# the ground reach 0.2 m below it with no fade on z, so the road has the volume's full weight.
def track_box(name, s0, lateral, z, size, probes, fade, **extra):
    x, y, tx, ty = at(s0)
    v = {"name": name, "center": r3((x + lateral * ty, y - lateral * tx, z)), "size": r3(size),
         "rotate": {"yaw": round(yaw_of(tx, ty), 3)}, "probes": probes, "fade": r3(fade)}
    v.update(extra)
    return v

tx0, ty0, tx1, ty1 = *at(S_TUN0)[:2], *at(S_TUN1)[:2]
tunnel_mid = ((tx0 + tx1) / 2, (ty0 + ty1) / 2)
tunnel_len = math.dist((tx0, ty0), (tx1, ty1))
tunnel_yaw = yaw_of((tx1 - tx0) / tunnel_len, (ty1 - ty0) / tunnel_len)
post = next(i for i in instances if i["name"] == "grandstand_post_0")["transform"]["translate"]
probes = {
  "faceSize": 16,
  "timeAveraging": 0.5,
  "volumes": [
    # The start straight where the chase camera drives: a box rotated to the track.
    track_box("start_straight", 45.0, 0.0, 3.9, (30, 100, 8.2), [6, 16, 2], (4, 10, 0)),
    # Under and around the overpass deck (overlaps the start straight's end).
    track_box("overpass", S_OVER, 0.0, 2.9, (18, 16, 6.2), [4, 5, 2], (2, 3, 0)),
    # A 2D volume: one slice of probes at wheel height in front of the grandstand.
    track_box("grandstand_front", 30.0, -11.0, 1.1, (6, 60, 2.6), [3, 10, 1], (1.5, 5, 0), environment="start_straight"),
    # A single-point volume by a grandstand post.
    {"name": "post", "center": r3((post[0], post[1], 1.4)), "size": [4, 4, 3.2], "probes": [1, 1, 1], "fade": [1.5, 1.5, 0],
     "environment": "start_straight"},
    # The tunnel: no sun inside, lamps as lighting overrides.
    {"name": "tunnel", "center": r3((tunnel_mid[0], tunnel_mid[1], 3.15)), "size": r3((18, tunnel_len + 4, 6.7)),
     "rotate": {"yaw": round(tunnel_yaw, 3)}, "probes": [3, 9, 2], "fade": [1, 4, 0], "ambient": [0.05, 0.045, 0.035],
     "lights": [{"direction": [0, 0, 1], "color": [1.0, 0.85, 0.6], "intensity": 0.6}]},
  ],
}

clip = {
  "description": "A racing scene: a %.0f m closed track with barriers, an overpass, a tunnel, trees, buildings and four cars; "
                 "the camera chases the red car. Placed by a generator script (track geometry, then trees and buildings kept clear of it)." % LENGTH,
  "frames": {"first": 0, "last": 47, "fps": 24},
  "render": {"width": 1280, "height": 720},
  "camera": {"fov": 60, "near": 0.1, "far": 1500,
             "path": {"type": "chase", "target": "car_red", "distance": 8, "height": 2.6, "lookAhead": 20, "lookHeight": 1.0}},
  "sun": {"direction": r3((0.45, -0.35, 0.82)), "color": [1.0, 0.95, 0.86], "intensity": 3.0},
  "sky": {"zenith": [0.18, 0.36, 0.8], "horizon": [0.65, 0.75, 0.9], "intensity": 1.0},
  "stereo": {"interaxial": 0.12, "convergence": 12, "zMin": 1.5, "dBackPx": 24, "dFrontPx": 48},
  "materials": materials,
  "splines": splines,
  "instances": instances,
  "probes": probes,
  # Every frame feature: shadows of the cars in two cascades to 60 m (and the lightmap and
  # proxy shadows, which need no key), bloom off the floodlights, a graded look, MLAA, motion blur.
  "effects": {"shadowDistance": 60, "bloom": True, "bloomThreshold": 1.0, "bloomIntensity": 0.25,
              "grade": "warm", "mlaa": True, "motionBlur": True},
}

def dump(o, ind=0):
    # Compact arrays of numbers on one line, one instance per line: readable and diffable.
    sp = "  " * ind
    if isinstance(o, dict):
        if ind >= 2: return json.dumps(o)
        items = [f'{sp}  {json.dumps(k)}: {dump(v, ind + 1)}' for k, v in o.items()]
        return "{\n" + ",\n".join(items) + "\n" + sp + "}"
    if isinstance(o, list):
        if all(not isinstance(e, (dict, list)) for e in o) or ind >= 2: return json.dumps(o)
        return "[\n" + ",\n".join(f"{sp}  {dump(e, ind + 1)}" for e in o) + "\n" + sp + "]"
    return json.dumps(o)

clips = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clips")
open(os.path.join(clips, "track.json"), "w").write(dump(clip) + "\n")

# Four-player split screen: the same race, one chase camera per car (quadrants, row-major).
split = dict(clip)
split["description"] = "Four-player split screen of the track clip: one chase camera per car, in quadrants."
split["frames"] = {"first": 0, "last": 23, "fps": 24}
split["viewports"] = [{"type": "chase", "target": name, "distance": 8, "height": 2.6, "lookAhead": 20, "lookHeight": 1.0}
                      for name, _, _, _, _ in cars]
open(os.path.join(clips, "split4.json"), "w").write(dump(split) + "\n")
print("length %.1f m, min radius %.1f m, instances %d, trees %d, buildings %d" % (LENGTH, min_radius(), len(instances), nt, nb))
