"""The polyhedra of a packing group (a packing file's root, or a shear file's
/snapshots/NNN or /final) in world coordinates, from its /hulls and /particles
(layout in docs/file-formats.md): x_world = R(q) v + position, v the hull's
body-frame vertices, q = (w, x, y, z) the particle's orientation."""
import numpy as np


def rotation_matrices(quaternions):
    """[N, 3, 3] rotation matrices of unit quaternions (w, x, y, z) [N, 4]."""
    q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def world_polyhedra(group):
    """{particle: (vertices [V, 3] world, faces [F, 3])} for every polyhedron of the
    group; {} when it holds none (spheres, or a file written before polyhedra)."""
    particles = group["particles"]
    if "hull" not in particles or "hulls" not in group:
        return {}
    hull_of = particles["hull"][()]
    if not np.any(hull_of >= 0):
        return {}
    hulls = group["hulls"]
    vertex_offset, vertices = hulls["vertex_offset"][()], hulls["vertices"][()]
    face_offset, faces = hulls["face_offset"][()], hulls["faces"][()]
    position = particles["position"][()]
    rotation = rotation_matrices(particles["orientation"][()])
    shapes = {}
    for particle in np.flatnonzero(hull_of >= 0):
        h = int(hull_of[particle])
        body = vertices[vertex_offset[h]:vertex_offset[h + 1]]
        shapes[int(particle)] = (body @ rotation[particle].T + position[particle],
                                 faces[face_offset[h]:face_offset[h + 1]].astype(int))
    return shapes


def polyhedron_volume(vertices, faces):
    """Volume of a closed triangulated surface, faces counter-clockwise from outside."""
    v = np.asarray(vertices, float)[np.asarray(faces, int)]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6)
