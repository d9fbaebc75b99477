"""The two things the JAM-layout checks read from our ASCII VTP files (check_jam_h5.py,
check_jam_paraview_states.py): the points, and the named arrays of a CellData or PointData block."""
import re

import numpy as np


def vtp_points(path):
    text = open(path).read()
    block = text[text.index("<Points>"):text.index("</Points>")]
    return np.array([float(x) for x in re.search(r">([^<]*)</DataArray>", block).group(1).split()]).reshape(-1, 3)


def vtp_arrays(path, kind="CellData"):
    """{name: values} of the file's `kind` block (empty when the file has none)."""
    text = open(path).read()
    if f"<{kind}" not in text:
        return {}
    block = text[text.index("<" + kind):text.index("</" + kind + ">")]
    return {m.group(1): np.array([float(x) for x in m.group(2).split()])
            for m in re.finditer(r'<DataArray[^>]*Name="([^"]+)"[^>]*>([^<]*)</DataArray>', block)}
