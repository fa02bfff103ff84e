#!/usr/bin/python3
"""Writes the test meshes of this folder: one 40 mm cube (vertices at +-20, in
millimetres, 12 outward triangles) in every format tactex reads through Assimp.
usage: make_meshes.py [DIR]"""
import base64
import json
import os
import struct
import sys

V = [(-20, -20, -20), (20, -20, -20), (20, 20, -20), (-20, 20, -20),
     (-20, -20, 20), (20, -20, 20), (20, 20, 20), (-20, 20, 20)]
F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
     (2, 3, 7), (2, 7, 6), (1, 2, 6), (1, 6, 5), (3, 0, 4), (3, 4, 7)]


def normal(f):
    a, b, c = (V[i] for i in f)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    l = sum(x * x for x in n) ** 0.5
    return [x / l for x in n]


def main(d):
    with open(os.path.join(d, "cube_mm.stl"), "w") as f:
        f.write("solid cube\n")
        for t in F:
            f.write(" facet normal %g %g %g\n  outer loop\n" % tuple(normal(t)))
            for i in t:
                f.write("   vertex %g %g %g\n" % V[i])
            f.write("  endloop\n endfacet\n")
        f.write("endsolid cube\n")
    with open(os.path.join(d, "cube_mm.ply"), "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
                "element face 12\nproperty list uchar int vertex_indices\nend_header\n")
        f.writelines("%g %g %g\n" % v for v in V)
        f.writelines("3 %d %d %d\n" % t for t in F)
    with open(os.path.join(d, "cube_mm.off"), "w") as f:
        f.write("OFF\n8 12 0\n")
        f.writelines("%g %g %g\n" % v for v in V)
        f.writelines("3 %d %d %d\n" % t for t in F)
    with open(os.path.join(d, "cube_mm.obj"), "w") as f:
        f.writelines("v %g %g %g\n" % v for v in V)
        f.writelines("f %d %d %d\n" % tuple(i + 1 for i in t) for t in F)
    pos = b"".join(struct.pack("<3f", *v) for v in V)
    idx = b"".join(struct.pack("<3H", *t) for t in F)
    buf = pos + idx
    gltf = {
        "asset": {"version": "2.0"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "buffers": [{"byteLength": len(buf),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(buf).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos), "target": 34962},
                        {"buffer": 0, "byteOffset": len(pos), "byteLength": len(idx), "target": 34963}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                       "min": [-20, -20, -20], "max": [20, 20, 20]},
                      {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}],
    }
    with open(os.path.join(d, "cube_mm.gltf"), "w") as f:
        json.dump(gltf, f, indent=1)
    with open(os.path.join(d, "cube_mm.dae"), "w") as f:
        f.write('<?xml version="1.0" encoding="utf-8"?>\n'
                '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">\n'
                ' <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>\n'
                ' <library_geometries><geometry id="cube" name="cube"><mesh>\n'
                '  <source id="cube-pos"><float_array id="cube-pos-array" count="24">'
                + " ".join("%g" % c for v in V for c in v) + '</float_array>\n'
                '   <technique_common><accessor source="#cube-pos-array" count="8" stride="3">'
                '<param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>'
                '</accessor></technique_common></source>\n'
                '  <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>\n'
                '  <triangles count="12"><input semantic="VERTEX" source="#cube-vtx" offset="0"/><p>'
                + " ".join("%d" % i for t in F for i in t) + '</p></triangles>\n'
                ' </mesh></geometry></library_geometries>\n'
                ' <library_visual_scenes><visual_scene id="s"><node id="n">'
                '<instance_geometry url="#cube"/></node></visual_scene></library_visual_scenes>\n'
                ' <scene><instance_visual_scene url="#s"/></scene>\n</COLLADA>\n')


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__)))
