"""The benchmarks' double-precision volume-rendering reference (Testing/Benchmarks/Support/
volume_reference.py) on scenes with a closed-form answer: a uniform cube seen through its centre
and off it (the over operator's product of segments is exp(-sigma L) for the chord L, which the test
computes from the cube's planes itself), two slabs of different colour in front of each other (the
nearer one is composited first), a VTK camera's rays through the pixel centres (the centre pixel
looks at the focal point, its neighbours one pixel's angle off), and the rectangle rule's error
falling with the step on a density that varies along the ray (the midpoint rule's h^2)."""
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Benchmarks", "Support"))
import volume_reference as vr  # noqa: E402
from af_test_support import Checks, parse_args  # noqa: E402

parse_args()
checks = Checks()

# A VTK camera's rays: the centre of an odd image looks at the focal point; the next pixel is one
# pixel's angle (view angle / height) off, up is up.
rays = vr.pixel_rays((0.0, -100.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 20.0, 15, 15)
checks.expect(np.allclose(rays[7, 7], [0.0, 1.0, 0.0]), "the centre pixel looks at the focal point")
tan = np.tan(np.radians(10.0)) * 2.0 / 15.0
checks.expect(np.allclose(rays[8, 7], np.array([0.0, 1.0, tan]) / np.hypot(1.0, tan)),
              "the pixel above the centre (row 0 at the bottom) looks one pixel's angle up: %s" % rays[8, 7])
checks.expect(np.allclose(rays[7, 8], np.array([tan, 1.0, 0.0]) / np.hypot(1.0, tan)),
              "the pixel right of the centre looks one pixel's angle right: %s" % rays[7, 8])

# A uniform cube of opacity 0.2 per mm, 20 mm wide (21 samples 1 mm apart), one colour.
n = 21
cube = np.ones((n, n, n))
origin = (-10.0, -10.0, -10.0)
colour = np.array([0.5, 0.25, 1.0])
table = np.tile(colour, (8, 1))
camera = ((0.0, -100.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 1.0), 20.0)
image = vr.render(cube, (1.0, 1.0, 1.0), origin, camera, (15, 15), table, (0.0, 2.0), [0.0, 0.2, 2.0, 0.2],
                  1.0, 0.5)
expected = colour * (1.0 - 0.8 ** 20)
checks.expect(np.allclose(image[7, 7], expected, atol=1e-12),
              "through the centre: colour (1 - 0.8^20) (%s against %s)" % (image[7, 7], expected))


worst = 0.0
position = np.array(camera[0])
for j, i in ((9, 7), (7, 11), (3, 12), (12, 2)):
    d = rays[j, i]
    t0 = (np.array([-10.0] * 3) - position) / np.where(d == 0, 1e-300, d)
    t1 = (np.array([10.0] * 3) - position) / np.where(d == 0, 1e-300, d)
    length = max(0.0, np.maximum(t0, t1).min() - np.minimum(t0, t1).max())
    exact = colour * (1.0 - 0.8 ** length)
    worst = max(worst, np.abs(image[j, i] - exact).max())
# The midpoint rule leaves at most one step's part of the chord out: here under 0.5 mm.
checks.expect(worst < 0.5 * np.log(1 / 0.8) * 0.8 ** 19, "off the centre within a step's share (%.2e)" % worst)

# Two slabs, red in front (y < 0 seen from -y) and blue behind: red first, blue through it.
slabs = np.where(np.arange(n)[None, :, None] < 10, 0.0, 1.0) * np.ones((n, n, n))
table = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
image = vr.render(slabs, (1.0, 1.0, 1.0), origin, camera, (15, 15), table, (0.0, 1.0), [0.0, 0.3, 1.0, 0.3],
                  1.0, 0.25)
through = image[7, 7]
front = 1.0 - 0.7 ** 10
checks.expect(abs(through[0] - front) < 0.02 and abs(through[2] - (1.0 - front) * front) < 0.02,
              "the nearer slab is composited first (red %.4f against %.4f, blue %.4f against %.4f)"
              % (through[0], front, through[2], (1.0 - front) * front))

# A density rising along the ray: the error against exp(-integral) falls with the step.
ramp = np.broadcast_to(np.linspace(0.0, 1.0, n)[None, :, None], (n, n, n)).copy()
table = np.ones((4, 3))
errors = []
for step in (1.0, 0.5, 0.25):
    image = vr.render(ramp, (1.0, 1.0, 1.0), origin, camera, (15, 15), table, (0.0, 1.0), [0.0, 0.0, 1.0, 0.5],
                      1.0, step)
    # opacity o = v / 2 per mm, v from 0 to 1 over the 20 mm: sigma(y) = -ln(1 - (y + 10) / 40).
    y = np.linspace(-10.0, 10.0, 200001)
    sigma = -np.log(1.0 - (y + 10.0) / 40.0)
    exact = 1.0 - np.exp(-np.trapz(sigma, y))
    errors.append(abs(image[7, 7, 0] - exact))
print("ramp errors at 1, 0.5, 0.25 mm: %s" % ["%.2e" % e for e in errors])
checks.expect(errors[2] < errors[1] < errors[0] and errors[2] < 2e-3,
              "the reference converges with its step (%s)" % errors)
checks.finish()
