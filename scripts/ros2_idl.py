#!/usr/bin/python3
"""ROS 2 interface definitions (.msg/.srv/.action) -> the IDL of tactex's ROS 2 face.

Two outputs under OUT:
  ros2/<pkg>/<msg|srv|action>/<Name>.idl  the interfaces as ROS 2 itself writes them
                                          (rosidl_adapter, Debian python3-rosidl)
  tactex_ros2_dds.idl                     every type as it travels on the wire under
                                          rmw_fastrtps: `pkg::msg::dds_::Name_`, services'
                                          `Name_Request_` / `Name_Response_`, actions'
                                          implicit SendGoal / GetResult / FeedbackMessage
                                          types (rosidl_parser's definitions); one file in
                                          dependency order, for fastddsgen and Cyclone's idlc

Usage: ros2_idl.py SRC_DIR OUT_DIR
SRC_DIR holds <pkg>/<msg|srv|action>/<Name>.<ext> (idl/ros2 in the source tree).
Needs /usr/bin/python3 with rosidl_adapter, rosidl_parser and empy (scripts/install_deps.sh).
"""
import pathlib
import sys

from rosidl_adapter.action import convert_action_to_idl
from rosidl_adapter.msg import convert_msg_to_idl
from rosidl_adapter.srv import convert_srv_to_idl
from rosidl_parser import definition as d
from rosidl_parser.parser import parse_idl_file

CONVERTERS = {"msg": convert_msg_to_idl, "srv": convert_srv_to_idl, "action": convert_action_to_idl}

# IDL 4 names of ROS 2's basic types as classic IDL (what fastddsgen 2.3 and
# idlc 0.10 both read); the CDR of each is the same size and alignment.
BASIC = {
    "boolean": "boolean", "octet": "octet", "char": "char", "wchar": "wchar",
    "uint8": "octet", "int8": "char", "int16": "short", "uint16": "unsigned short",
    "int32": "long", "uint32": "unsigned long", "int64": "long long",
    "uint64": "unsigned long long", "float": "float", "double": "double",
    "long double": "long double",
}


def wire_name(nt):
    """NamespacedType -> its rmw_fastrtps wire name (pkg::kind::dds_::Name_)."""
    return "::".join(list(nt.namespaces) + ["dds_", nt.name + "_"])


def nestable(t):
    if isinstance(t, d.BasicType):
        return BASIC[t.typename]
    if isinstance(t, d.NamespacedType):
        return wire_name(t)
    if isinstance(t, d.BoundedString):
        return "string<%d>" % t.maximum_size
    if isinstance(t, d.UnboundedString):
        return "string"
    if isinstance(t, d.BoundedWString):
        return "wstring<%d>" % t.maximum_size
    if isinstance(t, d.UnboundedWString):
        return "wstring"
    raise ValueError("unsupported ROS 2 type %r" % (t,))


def member(m):
    t = m.type
    if isinstance(t, d.Array):
        return "%s %s[%d];" % (nestable(t.value_type), m.name, t.size)
    if isinstance(t, d.BoundedSequence):
        return "sequence<%s, %d> %s;" % (nestable(t.value_type), t.maximum_size, m.name)
    if isinstance(t, d.UnboundedSequence):
        return "sequence<%s> %s;" % (nestable(t.value_type), m.name)
    return "%s %s;" % (nestable(t), m.name)


def depends(structure):
    out = []
    for m in structure.members:
        t = m.type.value_type if isinstance(m.type, d.AbstractNestedType) else m.type
        if isinstance(t, d.NamespacedType):
            out.append(tuple(t.namespaces) + (t.name,))
    return out


def structures(content):
    for e in content.elements:
        if isinstance(e, d.Message):
            yield e.structure
        elif isinstance(e, d.Service):
            yield e.request_message.structure
            yield e.response_message.structure
        elif isinstance(e, d.Action):
            yield e.goal.structure
            yield e.result.structure
            yield e.feedback.structure
            for s in (e.send_goal_service, e.get_result_service):
                yield s.request_message.structure
                yield s.response_message.structure
            yield e.feedback_message.structure


def emit(s):
    nt = s.namespaced_type
    lines = []
    for ns in nt.namespaces:
        lines.append("module %s {" % ns)
    lines.append("module dds_ {")
    lines.append("struct %s_ {" % nt.name)
    for m in s.members:
        lines.append("  " + member(m))
    lines.append("};")
    lines.append("};" * (len(nt.namespaces) + 1))
    return "\n".join(lines)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    src = pathlib.Path(argv[1]).resolve()
    out = pathlib.Path(argv[2]).resolve()
    ros_root = out / "ros2"
    files = sorted(p for p in src.glob("*/*/*") if p.parent.name in CONVERTERS and p.suffix[1:] == p.parent.name)
    if not files:
        sys.stderr.write("ros2_idl: no interface files under %s\n" % src)
        return 1
    idl_files = []
    for f in files:
        pkg, kind = f.parent.parent.name, f.parent.name
        dest = ros_root / pkg / kind
        dest.mkdir(parents=True, exist_ok=True)
        CONVERTERS[kind](src / pkg, pkg, pathlib.Path(kind) / f.name, dest)
        idl_files.append(pathlib.Path(pkg) / kind / (f.stem + ".idl"))

    found = {}
    for rel in idl_files:
        parsed = parse_idl_file(d.IdlLocator(ros_root, rel))
        for s in structures(parsed.content):
            key = tuple(s.namespaced_type.namespaces) + (s.namespaced_type.name,)
            found[key] = s
    ordered, done = [], set()

    def visit(key, path=()):
        if key in done:
            return
        if key not in found:
            raise SystemExit("ros2_idl: %s needs %s, which is not under %s" % (path[-1], "/".join(key), src))
        for dep in depends(found[key]):
            visit(dep, path + ("/".join(key),))
        done.add(key)
        ordered.append(found[key])

    for key in sorted(found):
        visit(key)

    text = [
        "// The wire types of tactex's ROS 2 face, as rmw_fastrtps names them",
        "// (pkg::msg::dds_::Name_). Generated by scripts/ros2_idl.py from the ROS 2",
        "// interface definitions in idl/ros2 (installed: share/tactex/idl/ros2);",
        "// docs/PROTOCOL.md has the topics, services and QoS.",
        "",
    ]
    text += [emit(s) for s in ordered]
    (out / "tactex_ros2_dds.idl").write_text("\n".join(text) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
