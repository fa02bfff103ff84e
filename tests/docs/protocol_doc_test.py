#!/usr/bin/env python3
"""docs/PROTOCOL.md says what the code and the QoS file do: its tables are
compared with config/tactex_qos.xml (participant and endpoint profiles:
reliability, max_blocking_time, durability, history, lifespan, deadline,
publish mode), with the endpoints the code creates (topic, IDL type, profile,
filtered or not, from services/dds/src/*.cpp), with the IDL (every struct named
and every struct described, keys) and with protocol.hpp / protocol.cpp (every
goal state and reason code with its value and name).

usage: protocol_doc_test.py SOURCE_DIR
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"


def table(doc, marker):
    """The rows (lists of cells, backticks stripped) of the table after <!-- marker: -->."""
    m = re.search(r"<!-- " + marker + r":.*?-->\n((?:\|.*\n)+)", doc)
    if not m:
        raise SystemExit(f"docs/PROTOCOL.md: no table marked '<!-- {marker}: ... -->'")
    rows = []
    for line in m.group(1).splitlines()[2:]:  # header and rule
        rows.append([c.strip().replace("`", "") for c in line.strip().strip("|").split("|")])
    return rows


def seconds(node):
    """A Fast DDS XML duration (<sec>, <nanosec>) in seconds."""
    sec = node.find(NS + "sec")
    nsec = node.find(NS + "nanosec")
    return (float(sec.text) if sec is not None else 0.0) + (float(nsec.text) * 1e-9 if nsec is not None else 0.0)


def doc_seconds(cell):
    m = re.fullmatch(r"([0-9.]+) (s|ms)", cell)
    if not m:
        return None
    return float(m.group(1)) * (1e-3 if m.group(2) == "ms" else 1.0)


def xml_endpoint(e):
    """What the doc's QoS table states of one data_writer / data_reader profile."""
    writer = e.tag == NS + "data_writer"
    q = e.find(NS + "qos")
    rel = q.find(NS + "reliability")
    out = {"reliability": rel.find(NS + "kind").text}
    mbt = rel.find(NS + "max_blocking_time")
    out["max_blocking_time"] = seconds(mbt) if mbt is not None else ("default" if writer else "—")
    out["durability"] = q.find(NS + "durability/" + NS + "kind").text
    h = e.find(NS + "topic/" + NS + "historyQos")
    out["history"] = h.find(NS + "kind").text + (" " + h.find(NS + "depth").text if h.find(NS + "depth") is not None else "")
    ls = q.find(NS + "lifespan/" + NS + "duration")
    out["lifespan"] = seconds(ls) if ls is not None else "infinite"
    dl = q.find(NS + "deadline/" + NS + "period")
    out["deadline"] = seconds(dl) if dl is not None else "none"
    pm = q.find(NS + "publishMode/" + NS + "kind")
    out["publish mode"] = (pm.text if pm is not None else "SYNCHRONOUS") if writer else "—"
    return out


def check_qos(doc, xml_path, failures):
    # Fast DDS's parser takes "--" inside comments, XML (and expat) does not
    root = ET.fromstring(re.sub(r"<!--.*?-->", "", pathlib.Path(xml_path).read_text(), flags=re.S))
    profiles = root.find(NS + "profiles")
    xml = {e.get("profile_name"): xml_endpoint(e) for e in profiles
           if e.tag in (NS + "data_writer", NS + "data_reader")}
    cols = ["reliability", "max_blocking_time", "durability", "history", "lifespan", "deadline", "publish mode"]
    rows = {r[0]: dict(zip(cols, r[1:])) for r in table(doc, "qos")}
    for name in sorted(set(xml) - set(rows)):
        failures.append(f"QoS profile {name} of the XML is not in PROTOCOL.md's QoS table")
    for name in sorted(set(rows) - set(xml)):
        failures.append(f"PROTOCOL.md's QoS table lists {name}, which the XML does not have")
    for name in sorted(set(xml) & set(rows)):
        for col in cols:
            want, said = xml[name][col], rows[name].get(col, "")
            same = doc_seconds(said) is not None and abs(doc_seconds(said) - want) < 1e-9 \
                if isinstance(want, float) else said == want
            if not same:
                failures.append(f"{name} {col}: the XML has {want}, PROTOCOL.md says '{said}'")
    # participant profiles: names and the lease (3 s) / announcement (1 s) periods
    parts = {}
    for p in profiles.findall(NS + "participant"):
        dc = p.find(NS + "rtps/" + NS + "builtin/" + NS + "discovery_config")
        parts[p.get("profile_name")] = (seconds(dc.find(NS + "leaseDuration")), seconds(dc.find(NS + "leaseAnnouncement")))
    prow = {r[0]: r for r in table(doc, "participants")}
    if set(prow) != set(parts):
        failures.append(f"participant profiles: the XML has {sorted(parts)}, PROTOCOL.md {sorted(prow)}")
    for name in set(prow) & set(parts):
        lease, announce = parts[name]
        if doc_seconds(prow[name][2]) != lease or doc_seconds(prow[name][3]) != announce:
            failures.append(f"{name}: lease {lease} s / announcement {announce} s in the XML, "
                            f"PROTOCOL.md says {prow[name][2]} / {prow[name][3]}")


def code_endpoints(src):
    """(topic, type, profile, filtered) of every endpoint services/dds creates."""
    text = "\n".join(p.read_text() for p in sorted((src / "services/dds/src").glob("*.cpp")))
    found = set()
    pat = re.compile(r"(Writer|FilteredReader|Reader)<msg::(\w+)PubSubType>\(\s*"
                     r"(?:TopicName\(\s*s\s*,\s*\"(\w+)\"\s*\)|(?:detail::)?(kServicesTopic))\s*,\s*\"(\w+)\"")
    for kind, typ, leaf, services, profile in pat.findall(text):
        topic = f"tactex/<service>/{leaf}" if leaf else "kServicesTopic"
        found.add((topic, typ, profile, kind))
    return found


def check_topics(doc, src, failures):
    hdr = (src / "services/dds/src/dds_participant.hpp").read_text()
    cpp = (src / "services/dds/src/dds_participant.cpp").read_text()
    m = re.search(r'kServicesTopic\s*=\s*"([^"]+)"', hdr)
    services_topic = m.group(1) if m else None
    if not re.search(r'return "tactex/" \+ service \+ "/" \+ leaf;', cpp):
        failures.append("detail::TopicName no longer makes tactex/<service>/<leaf>: update PROTOCOL.md and this test")
    m = re.search(r'kAddresseeFilterClass\s*=\s*"([^"]+)"', hdr)
    if not m or f"`{m.group(1)}`" not in doc:
        failures.append(f"the filter class {m.group(1) if m else '?'} is not in PROTOCOL.md")
    m = re.search(r'kAddresseeExpression\s*=\s*"([^"]+)"', hdr)
    if not m or f"`{m.group(1)}`" not in doc:
        failures.append(f"the filter expression {m.group(1) if m else '?'} is not in PROTOCOL.md")

    rows = table(doc, "topics")
    doc_topics = {}
    for topic, typ, key, wrote, read, wprof, rprof in rows:
        if topic == services_topic:
            topic = "kServicesTopic"
        doc_topics[topic] = (typ, key, wrote, read, wprof, rprof)
    code = code_endpoints(src)
    code_topics = {t for t, *_ in code}
    if len(code) < 10:
        failures.append(f"found only {len(code)} endpoints in services/dds/src: the pattern of this test is stale")
    for t in sorted(code_topics - set(doc_topics)):
        failures.append(f"the code uses topic {t}, PROTOCOL.md's topic table does not list it")
    for t in sorted(set(doc_topics) - code_topics):
        failures.append(f"PROTOCOL.md lists topic {t}, which no endpoint in services/dds/src uses")
    for topic, typ, profile, kind in sorted(code):
        if topic not in doc_topics:
            continue
        dtyp, key, wrote, read, wprof, rprof = doc_topics[topic]
        if typ != dtyp:
            failures.append(f"{topic}: the code's type is {typ}, PROTOCOL.md says {dtyp}")
        want = wprof if kind == "Writer" else rprof
        if profile != want:
            failures.append(f"{topic}: the code's {kind.lower()} uses profile {profile}, PROTOCOL.md says {want}")
        if kind == "FilteredReader" and "filtered" not in read:
            failures.append(f"{topic}: read through the addressee filter, PROTOCOL.md does not say 'filtered'")
    return doc_topics


def check_ros2(doc, src, failures):
    """The ROS 2 face's table against ros2_face.cpp: names by ROS 2's mapping
    (topic /x -> rt/x, service /s -> rq/sRequest and rr/sReply), the code's
    names (Ros2Names), types and profiles."""
    cpp = (src / "services/dds/src/ros2_face.cpp").read_text()
    names = {}
    for field, prefix, base, tail in re.findall(r'(\w+) = "(rt|rq|rr)/"(?: \+ (base|act))?(?: \+ "([^"]*)")?;', cpp):
        stem = {"base": "tactex/<service>", "act": "tactex/<service>/explore/_action/", "": ""}[base]
        names[field] = f"{prefix}/{stem}{tail}"
    m = re.search(r'joint_states = "([^"]+)"', cpp)
    if m:
        names["joint_states"] = m.group(1)
    code = {}
    for kind, typ, field, profile in re.findall(
            r'(Writer|Reader)<(\w+::\w+)_PubSubType>\(\s*names_\.(\w+),\s*"(\w+)"', cpp):
        code[names.get(field, field)] = (typ, kind, profile)
    # the namespace aliases of the face's files (its private header has them)
    impl = (src / "services/dds/src/ros2_face_impl.hpp").read_text()
    aliases = dict(re.findall(r"namespace (\w+) = ([\w:]+);", cpp + impl))
    rows = table(doc, "ros2")
    if len(code) < 12:
        failures.append(f"found only {len(code)} ROS 2 endpoints in ros2_face.cpp: the pattern of this test is stale")
    seen = set()
    for ros, dds, typ, wrote, wprof, rprof in rows:
        mapped = {"rt": "rt" + ros, "rq": "rq" + ros + "Request", "rr": "rr" + ros + "Reply"}[dds[:2]]
        if dds != mapped:
            failures.append(f"{ros}: ROS 2 maps it to {mapped}, PROTOCOL.md says {dds}")
        seen.add(dds)
        if dds not in code:
            failures.append(f"PROTOCOL.md lists {dds}, which ros2_face.cpp does not create")
            continue
        ctyp, kind, profile = code[dds]
        ns, name = ctyp.split("::")
        full = aliases.get(ns, ns) + "::" + name + "_"
        if full != typ:
            failures.append(f"{dds}: the code's type is {full}, PROTOCOL.md says {typ}")
        want = wprof if kind == "Writer" else rprof
        if profile != want:
            failures.append(f"{dds}: the code's {kind.lower()} uses {profile}, PROTOCOL.md says {want}")
    for dds in sorted(set(code) - seen):
        failures.append(f"ros2_face.cpp creates {dds}, PROTOCOL.md's ROS 2 table does not list it")


def idl_structs(idl):
    """struct name -> list of key member names."""
    text = re.sub(r"//.*", "", idl)
    out = {}
    for m in re.finditer(r"struct\s+(\w+)\s*\{(.*?)\};", text, re.S):
        out[m.group(1)] = re.findall(r"@key\s+[\w<>, ]+?\s+(\w+)\s*(?:\[\d+\])?\s*;", m.group(2))
    return out


def check_idl(doc, src, doc_topics, failures):
    structs = idl_structs((src / "idl/tactex_msgs.idl").read_text())
    if len(structs) < 10:
        failures.append(f"found only {len(structs)} structs in the IDL: the pattern of this test is stale")
    for topic, (typ, key, *_rest) in doc_topics.items():
        if typ not in structs:
            failures.append(f"{topic}: type {typ} is not a struct of idl/tactex_msgs.idl")
            continue
        keys = [] if key == "keyless" else [k.strip() for k in key.split(",")]
        if keys != structs[typ]:
            failures.append(f"{topic}: {typ}'s keys are {structs[typ] or 'none (keyless)'}, PROTOCOL.md says {key}")
    for name in sorted(structs):
        if not re.search(r"`" + name + r"`", doc):
            failures.append(f"IDL struct {name} is not named in PROTOCOL.md")
    # every capitalised name in backticks is an IDL struct or one of the classes the doc cites
    for name in sorted(set(re.findall(r"`(?:tactex::msg::)?([A-Z][a-z][A-Za-z0-9]*)`", doc))):
        known = name in structs or name in {"ExplorationClient", "ExplorationService", "KeylessLimits",
                                            "SafePubSubType", "ServiceStats", "DataRepresentationQosPolicy",
                                            "ServiceConfig", "ClientConfig", "ReasonCode", "GoalState"}
        if not known:
            failures.append(f"PROTOCOL.md names `{name}`, which is neither an IDL struct nor a known class")


def enum_values(hpp, enum):
    """name -> value of an enum class of protocol.hpp (values implicit or '= n')."""
    m = re.search(r"enum class " + enum + r"\s*:\s*[\w:]+\s*\{(.*?)\};", hpp, re.S)
    body = re.sub(r"///<.*|//.*", "", m.group(1))
    out, n = {}, 0
    for item in [i.strip() for i in body.split(",") if i.strip()]:
        name, _, val = item.partition("=")
        if val.strip():
            n = int(val.strip())
        out[name.strip()] = n
        n += 1
    return out


def check_codes(doc, src, failures):
    hpp = (src / "services/dds/include/tactex/dds/protocol.hpp").read_text()
    cpp = (src / "services/dds/src/protocol.cpp").read_text()
    for enum, marker, name_col in (("ReasonCode", "reasons", 1), ("GoalState", "states", 1)):
        values = enum_values(hpp, enum)
        names = dict(re.findall(r"case " + enum + r"::(\w+): return \"(\w+)\";", cpp))
        rows = {r[name_col]: r[0] for r in table(doc, marker)}
        if len(values) < 7:
            failures.append(f"{enum}: found only {len(values)} values in protocol.hpp: the pattern is stale")
        for k, v in values.items():
            name = names.get(k)
            if name is None:
                failures.append(f"{enum}::{k} has no name in protocol.cpp")
                continue
            if name not in rows:
                failures.append(f"{enum} {name} ({v}) is not in PROTOCOL.md's {marker} table")
            elif rows[name] != str(v):
                failures.append(f"{enum} {name}: value {v} in protocol.hpp, PROTOCOL.md says {rows[name]}")
        for name in sorted(set(rows) - set(names.values())):
            failures.append(f"PROTOCOL.md's {marker} table lists {name}, which protocol.cpp does not name")


def main():
    src = pathlib.Path(sys.argv[1]).resolve()
    doc = (src / "docs/PROTOCOL.md").read_text()
    failures = []
    check_qos(doc, src / "config/tactex_qos.xml", failures)
    doc_topics = check_topics(doc, src, failures)
    check_idl(doc, src, doc_topics, failures)
    check_codes(doc, src, failures)
    check_ros2(doc, src, failures)
    if failures:
        print("docs/PROTOCOL.md disagrees with the code or the QoS file:")
        for f in failures:
            print("  " + f)
        return 1
    print(f"docs/PROTOCOL.md agrees: {len(doc_topics)} topics, QoS profiles, IDL structs, states, reason codes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
