"""The OpenSim .sto/.mot reader of the gait folder's check scripts (compare_comak.py,
check_both_knees.py): {column: [values]} after the header's `endheader` line."""


def read_sto(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    end = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
    names = lines[end + 1].split("\t")
    rows = [[float(x) for x in l.split("\t")] for l in lines[end + 2:] if l.strip()]
    return {n: [r[i] for r in rows] for i, n in enumerate(names)}
