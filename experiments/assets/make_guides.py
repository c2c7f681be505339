#!/usr/bin/python3
"""Regenerates the bundled guide images (Debian's python3 with numpy and matplotlib).

strokes.png  a lighting plan of a few bold, soft brush strokes, like the paper's Figure 3(b)
foliage.png  a foliage-shadow plan like the paper's Figure 7(c): light falls through a canopy
             onto the ground, with a bright clearing in the middle (grey = how much light)
shapes.png   another kind of drawing: hard-edged white shapes (a disc, a ring, a bar, a star)
             and thin lines from 1 to 6 pixels wide on black, antialiased; thin and light strokes
             are where defaults tuned to soft plans leave gaps
ramp.png     a horizontal grey ramp, 0 at the left to 1 at the right (512x192): every grey
             between black and white, where a binary reading of grey shows as a hard step
rooftop.png  a grey plan of the paper's rooftop kind (its Figure 1): a dark-grey ground, a
             light-grey bar across it and a bright figure standing on the bar
"""
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg


def blur(img, sigma):
    r = int(3 * sigma)
    x = np.arange(-r, r + 1)
    k = np.exp(-x * x / (2 * sigma * sigma))
    k /= k.sum()
    img = np.pad(img, r, mode="edge")  # no dark rim at the borders
    img = np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 0, img)
    img = np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 1, img)
    return img[r:-r, r:-r]


def stroke(img, pts, width, value):
    h, w = img.shape
    yy, xx = np.mgrid[0:h, 0:w]
    t = np.linspace(0, 1, 200)
    p = np.array(pts, dtype=float)
    # quadratic Bezier through the control points
    curve = ((1 - t) ** 2)[:, None] * p[0] + (2 * (1 - t) * t)[:, None] * p[1] + (t**2)[:, None] * p[2]
    for (cx, cy), tt in zip(curve, t):
        wd = width * (0.6 + 0.4 * np.sin(np.pi * tt))
        m = (xx - cx) ** 2 + (yy - cy) ** 2 <= wd * wd
        img[m] = np.maximum(img[m], value)


def strokes():
    img = np.zeros((384, 512))
    stroke(img, [(60, 300), (200, 120), (450, 90)], 34, 1.0)
    stroke(img, [(90, 80), (260, 200), (300, 340)], 22, 0.75)
    stroke(img, [(330, 260), (420, 230), (480, 330)], 18, 0.55)
    return np.clip(blur(img, 5.0), 0, 1)


def foliage():
    h, w = 384, 512
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.full((h, w), 0.35)  # dappled shade everywhere
    img[((xx - 250) / 120.0) ** 2 + ((yy - 200) / 95.0) ** 2 <= 1.0] = 1.0  # the sunlit clearing
    img[xx < 60] = 0.1  # deep shade at the trunk side
    return np.clip(blur(img, 9.0), 0, 1)


def shapes():
    h, w = 384, 512
    ss = 4  # supersampled, then box-filtered: antialiased edges
    yy, xx = np.mgrid[0 : h * ss, 0 : w * ss] / ss
    img = np.zeros((h * ss, w * ss))
    img[(xx - 110) ** 2 + (yy - 110) ** 2 <= 70**2] = 1.0  # disc
    r = np.hypot(xx - 400, yy - 120)
    img[(r >= 45) & (r <= 75)] = 1.0  # ring
    img[(xx >= 60) & (xx <= 260) & (yy >= 250) & (yy <= 300)] = 1.0  # bar
    a = np.arctan2(yy - 300, xx - 400)
    star_r = 70 * (0.55 + 0.45 * np.cos(5 * a))
    img[np.hypot(xx - 400, yy - 300) <= star_r] = 1.0  # star
    for k, width in enumerate([1, 2, 3, 4, 6]):  # thin lines, slanted
        x0 = 185 + 25 * k
        d = np.abs((xx - x0) - 0.2 * (yy - 30)) / np.hypot(1, 0.2)
        img[(d <= width / 2) & (yy >= 30) & (yy <= 220)] = 1.0
    img[(np.abs(yy - 350) <= 1) & (xx >= 40) & (xx <= 300)] = 0.8  # a light thin line
    return img.reshape(h, ss, w, ss).mean(axis=(1, 3))


def ramp():
    return np.tile(np.linspace(0.0, 1.0, 512), (192, 1))


def rooftop():
    h, w = 384, 512
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.full((h, w), 0.2)  # the dark-grey ground: some light everywhere
    img[(yy >= 250) & (yy <= 300)] = 0.6  # a light-grey bar, a lit ledge
    body = ((xx - 256) / 38.0) ** 2 + ((yy - 190) / 62.0) ** 2 <= 1.0
    head = (xx - 256) ** 2 + (yy - 105) ** 2 <= 26**2
    legs = (np.abs(xx - 256) <= 30) & (yy >= 230) & (yy <= 275)
    img[body | head | legs] = 1.0  # the bright figure
    return np.clip(blur(img, 1.5), 0, 1)


if __name__ == "__main__":
    mpimg.imsave("ramp.png", ramp(), cmap="gray", vmin=0, vmax=1)
    mpimg.imsave("rooftop.png", rooftop(), cmap="gray", vmin=0, vmax=1)
    mpimg.imsave("shapes.png", shapes(), cmap="gray", vmin=0, vmax=1)
    mpimg.imsave("strokes.png", strokes(), cmap="gray", vmin=0, vmax=1)
    mpimg.imsave("foliage.png", foliage(), cmap="gray", vmin=0, vmax=1)
