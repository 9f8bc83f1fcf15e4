"""modelDescription.xml of a :class:`~offshore_ocp.fmu.component.Component` (FMI 2.0,
co-simulation): inputs, outputs and tunable parameters, value references in that order."""
import math
from datetime import datetime, timezone
from xml.etree import ElementTree as ET

# SI base-unit exponents of the units the devices name
UNITS = {"m": {"m": "1"}, "m/s": {"m": "1", "s": "-1"}, "m/s2": {"m": "1", "s": "-2"},
         "rad": {"rad": "1"}, "rad/s": {"rad": "1", "s": "-1"}, "rad/s2": {"rad": "1", "s": "-2"},
         "N": {"kg": "1", "m": "1", "s": "-2"}, "N/m": {"kg": "1", "s": "-2"}, "s": {"s": "1"},
         "1/s": {"s": "-1"}, "1/s2": {"s": "-2"}}


def _real(element, v, start=True):
    attrs = {}
    if start:
        attrs["start"] = repr(float(v.start))
    if v.unit:
        attrs["unit"] = v.unit
    if math.isfinite(v.min):
        attrs["min"] = repr(float(v.min))
    if math.isfinite(v.max):
        attrs["max"] = repr(float(v.max))
    ET.SubElement(element, "Real", attrs)


def model_description(component, guid, version, sources):
    c = component
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": c.identifier, "guid": guid, "description": c.description,
        "generationTool": f"offshore_ocp {version}",
        "generationDateAndTime": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "flat", "numberOfEventIndicators": "0"})
    cs = ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": c.identifier, "needsExecutionTool": "false",
        "canHandleVariableCommunicationStepSize": "false", "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canNotUseMemoryManagementFunctions": "true",
        "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false"})
    files = ET.SubElement(cs, "SourceFiles")
    for name in sources:
        ET.SubElement(files, "File", {"name": name})
    units = sorted({v.unit for v in c.variables if v.unit})
    if units:
        defs = ET.SubElement(root, "UnitDefinitions")
        for u in units:
            ET.SubElement(ET.SubElement(defs, "Unit", {"name": u}), "BaseUnit", UNITS[u])
    cats = ET.SubElement(root, "LogCategories")
    for name, text in (("logStatusError", "refusals: the variable or argument and the reason"),
                       ("logAll", "the instance's life cycle")):
        ET.SubElement(cats, "Category", {"name": name, "description": text})
    stop = (c.table.shape[1] - 1) * c.period if c.table is not None else 60.0
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stopTime": repr(float(stop)),
                                              "stepSize": repr(float(c.period))})
    variables = ET.SubElement(root, "ModelVariables")
    ref = 0
    for v in c.inputs:
        sv = ET.SubElement(variables, "ScalarVariable", {"name": v.name, "valueReference": str(ref),
                                                         "description": v.description, "causality": "input",
                                                         "variability": "continuous"})
        _real(sv, v)
        ref += 1
    first_output = ref + 1                       # 1-based index in ModelVariables
    for v in c.outputs:
        sv = ET.SubElement(variables, "ScalarVariable", {"name": v.name, "valueReference": str(ref),
                                                         "description": v.description, "causality": "output",
                                                         "variability": c.output_variability,
                                                         "initial": "calculated"})
        _real(sv, v, start=False)
        ref += 1
    for v in c.parameters:
        sv = ET.SubElement(variables, "ScalarVariable", {"name": v.name, "valueReference": str(ref),
                                                         "description": v.description, "causality": "parameter",
                                                         "variability": "tunable", "initial": "exact"})
        _real(sv, v)
        ref += 1
    structure = ET.SubElement(root, "ModelStructure")
    outs = ET.SubElement(structure, "Outputs")
    initial = ET.SubElement(structure, "InitialUnknowns")
    for i in range(len(c.outputs)):
        ET.SubElement(outs, "Unknown", {"index": str(first_output + i)})
        ET.SubElement(initial, "Unknown", {"index": str(first_output + i)})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
