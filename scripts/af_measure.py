"""Measurements on AngioFusion outputs shared by the demo, the pvpython tests and the benchmarks."""
import math
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy


def field_matrix(field_data, name, rows, cols, tuple_index=0):
    """A row-major matrix stored as one tuple of a field-data array."""
    array = field_data.GetArray(name)
    return np.array([array.GetComponent(tuple_index, c) for c in range(rows * cols)]).reshape(rows, cols)


def image_array(image, name):
    """A 2D image's point array as (rows, columns): index [v, u]."""
    w, h, _ = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetArray(name)).reshape(h, w)


def pellets_from_truth(truth):
    """{label: frame position (mm)} for every pellet row of the phantom's truth table."""
    pellets = {}
    for row in range(truth.GetNumberOfRows()):
        if truth.GetColumnByName("Kind").GetValue(row) == "Pellet":
            pellets[truth.GetColumnByName("Label").GetValue(row)] = np.array(
                [truth.GetColumnByName(c).GetValue(row) for c in ("FrameX", "FrameY", "FrameZ")])
    return pellets


def pellet_centroid_errors(image, pellets, radius=12):
    """{label: distance (px)} between the centroid of 'Markers' around each pellet that lies at
    least `radius` px inside the image and the projection P X of its position."""
    markers = image_array(image, "Markers").astype(np.float64)
    h, w = markers.shape
    P = field_matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
    errors = {}
    for label, X in pellets.items():
        x = P @ np.append(X, 1.0)
        u, v = x[0] / x[2], x[1] / x[2]
        if not (radius <= u <= w - 1 - radius and radius <= v <= h - 1 - radius):
            continue
        u0, v0 = int(round(u)), int(round(v))
        window = markers[v0 - radius:v0 + radius + 1, u0 - radius:u0 + radius + 1]
        vv, uu = np.mgrid[v0 - radius:v0 + radius + 1, u0 - radius:u0 + radius + 1]
        total = window.sum()
        errors[label] = math.hypot((window * uu).sum() / total - u, (window * vv).sum() / total - v)
    return errors


def best_of(action, repeats=1):
    """(shortest wall time in seconds over `repeats` calls of action(), the last call's result)."""
    shortest, result = math.inf, None
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        result = action()
        shortest = min(shortest, time.perf_counter() - start)
    return shortest, result
