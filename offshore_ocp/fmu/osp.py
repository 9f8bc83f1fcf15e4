"""OspSystemStructure.xml: the controller and the plant FMUs connected for DNV's Open
Simulation Platform (libcosim's fixed-step master, one base step = the controller's period)."""
from xml.etree import ElementTree as ET

NAMESPACE = "http://opensimulationplatform.com/MSMI/OSPSystemStructure"


def unconnected(controller, plant):
    """The inputs of either that the other does not output, by name."""
    plant_out = {v.name for v in plant.outputs}
    ctl_out = {v.name for v in controller.outputs}
    return ([v.name for v in controller.inputs if v.name not in plant_out]
            + [v.name for v in plant.inputs if v.name not in ctl_out])


def connections(controller, plant):
    """(source simulator, name, target simulator, name) of every controller input the plant
    outputs and every plant input the controller outputs, by name."""
    missing = unconnected(controller, plant)
    if missing:
        raise ValueError(f"the plant and the controller do not connect: nothing outputs {', '.join(missing[:3])}"
                         + (f" and {len(missing) - 3} more" if len(missing) > 3 else ""))
    return ([("plant", v.name, "controller", v.name) for v in controller.inputs]
            + [("controller", v.name, "plant", v.name) for v in plant.inputs])


def system_structure(controller, plant, controller_file, plant_file):
    root = ET.Element("OspSystemStructure", {"xmlns": NAMESPACE, "version": "0.1"})
    ET.SubElement(root, "StartTime").text = "0.0"
    ET.SubElement(root, "BaseStepSize").text = repr(float(controller.period))
    ET.SubElement(root, "Algorithm").text = "fixedStep"
    sims = ET.SubElement(root, "Simulators")
    ET.SubElement(sims, "Simulator", {"name": "controller", "source": controller_file,
                                      "stepSize": repr(float(controller.period))})
    ET.SubElement(sims, "Simulator", {"name": "plant", "source": plant_file, "stepSize": repr(float(plant.period))})
    links = ET.SubElement(root, "Connections")
    for src, a, dst, b in connections(controller, plant):
        conn = ET.SubElement(links, "VariableConnection")
        ET.SubElement(conn, "Variable", {"simulator": src, "name": a})
        ET.SubElement(conn, "Variable", {"simulator": dst, "name": b})
    ET.indent(root)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
