"""OspSystemStructure.xml: the FMUs of an export connected for DNV's Open Simulation Platform
(libcosim's fixed-step master, one base step = the controller's period): every input of
each to the one output of another of the same name."""
from xml.etree import ElementTree as ET

NAMESPACE = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"


def _sources(simulators):
    found = {}
    for name, c in simulators.items():
        for v in c.outputs:
            found.setdefault(v.name, []).append(name)
    return found


def unconnected(simulators):
    """``(simulator, input)`` of every input no other simulator outputs."""
    sources = _sources(simulators)
    return [(name, v.name) for name, c in simulators.items() for v in c.inputs
            if not [s for s in sources.get(v.name, []) if s != name]]


def connections(simulators):
    """(source simulator, name, target simulator, name) of every input, by name;
    ``simulators``: {instance name: Component}."""
    missing = unconnected(simulators)
    if missing:
        raise ValueError(f"the FMUs do not connect: nothing outputs {', '.join(n for _, n in missing[:3])}"
                         + (f" and {len(missing) - 3} more" if len(missing) > 3 else ""))
    sources = _sources(simulators)
    links = []
    for name, c in simulators.items():
        for v in c.inputs:
            (source,) = [s for s in sources[v.name] if s != name]
            links.append((source, v.name, name, v.name))
    return links


def system_structure(simulators, files):
    """The XML of ``simulators`` ({instance name: Component}) in ``files`` ({instance name: .fmu})."""
    period = next(iter(simulators.values())).period
    root = ET.Element("OspSystemStructure", {"xmlns": NAMESPACE, "version": "0.1"})
    ET.SubElement(root, "StartTime").text = "0.0"
    ET.SubElement(root, "BaseStepSize").text = repr(float(period))
    ET.SubElement(root, "Algorithm").text = "fixedStep"
    sims = ET.SubElement(root, "Simulators")
    for name, c in simulators.items():
        ET.SubElement(sims, "Simulator", {"name": name, "source": files[name], "stepSize": repr(float(c.period))})
    links = ET.SubElement(root, "Connections")
    for src, a, dst, b in connections(simulators):
        conn = ET.SubElement(links, "VariableConnection")
        ET.SubElement(conn, "Variable", {"simulator": src, "name": a})
        ET.SubElement(conn, "Variable", {"simulator": dst, "name": b})
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
