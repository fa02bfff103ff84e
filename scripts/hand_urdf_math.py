"""Small linear algebra for scripts/generate_hand_urdf.py: 3-vectors as tuples,
3x3 matrices as tuples of rows, rigid transforms (Tf)."""

import math


def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vscale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


def mmul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def mvec(A, v):
    return tuple(sum(A[i][k] * v[k] for k in range(3)) for i in range(3))


def mT(A):
    return tuple(tuple(A[j][i] for j in range(3)) for i in range(3))


I3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rot_axis(axis, q):
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s, C = math.cos(q), math.sin(q), 1.0 - math.cos(q)
    return ((c + x * x * C, x * y * C - z * s, x * z * C + y * s),
            (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
            (z * x * C - y * s, z * y * C + x * s, c + z * z * C))


def rpy_to_mat(rpy):
    r, p, y = rpy
    return mmul(rot_axis((0, 0, 1), y), mmul(rot_axis((0, 1, 0), p), rot_axis((1, 0, 0), r)))


class Tf:
    def __init__(self, R=I3, p=(0.0, 0.0, 0.0)):
        self.R, self.p = R, p

    def __mul__(self, o):
        return Tf(mmul(self.R, o.R), vadd(mvec(self.R, o.p), self.p))

    def apply(self, v):
        return vadd(mvec(self.R, v), self.p)
