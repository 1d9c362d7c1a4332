"""Read a Wetpack .vti and .vtp with VTK's own XML readers and print what they hold as JSON."""
import json
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

vti_path, vtp_path = sys.argv[1], sys.argv[2]

r = vtk.vtkXMLImageDataReader()
r.SetFileName(vti_path)
r.Update()
img = r.GetOutput()
cells = {}
cd = img.GetCellData()
for k in range(cd.GetNumberOfArrays()):
    a = cd.GetArray(k)
    v = vtk_to_numpy(a)
    cells[a.GetName()] = {"components": a.GetNumberOfComponents(), "tuples": a.GetNumberOfTuples(),
                          "sum": float(v.sum()), "min": float(v.min()), "max": float(v.max())}

p = vtk.vtkXMLPolyDataReader()
p.SetFileName(vtp_path)
p.Update()
poly = p.GetOutput()
pts = vtk_to_numpy(poly.GetPoints().GetData()).tolist() if poly.GetNumberOfPoints() else []
pdata = {}
pd = poly.GetPointData()
for k in range(pd.GetNumberOfArrays()):
    a = pd.GetArray(k)
    pdata[a.GetName()] = vtk_to_numpy(a).tolist()

print(json.dumps({
    "dimensions": list(img.GetDimensions()),
    "spacing": list(img.GetSpacing()),
    "origin": list(img.GetOrigin()),
    "cells": cells,
    "points": pts,
    "point_data": pdata,
    "verts": poly.GetNumberOfVerts(),
}))
