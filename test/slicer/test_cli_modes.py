"""Every mode of the CLI module run with the command line 3D Slicer builds from its description
(slicer_cli_logic.py, transcribed from vtkSlicerCLIModuleLogic), Slicer's always-passed
defaults included: a label map with a surface and a report; a section list onto a spacing and
onto a reference grid; a tracked sequence; a contour file. Each run must give what the plain
command line gives. Negative controls: the description's earlier form (the label map as the
mandatory index-0 input) cannot run a sections mode in Slicer, and the defaults Slicer passes
for the label-map options are on the sections modes' command lines.

    python3 test_cli_modes.py CLI PHANTOM    (discinterp importable: PYTHONPATH=build/python)
"""

import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import vtk

import discinterp
import slicer_cli_logic as slicer

CLI = PHANTOM = None


def run(args, cwd):
    return subprocess.run(args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


class CLIModes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="dgi-cli-modes-")
        cls.dir = cls.tmp.name
        out = run([CLI, "--xml"], cls.dir)
        assert out.returncode == 0, out.stderr
        cls.xml = out.stdout
        for args in (["--shape", "sphere", "--size", "40", "--every", "4", "truth.nrrd", "sparse.nrrd"],
                     ["--shape", "sphere", "--size", "40", "--fan", "8", "truth.nrrd", "fan"]):
            r = run([PHANTOM] + args, cls.dir)
            assert r.returncode == 0, r.stderr
        cls.contours = os.path.join(cls.dir, "contours.vtk")
        write_contours(cls.contours)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def slicer_run(self, values, nodes):
        """The module run as Slicer runs it; returns (command line, the dense map read back)."""
        args = slicer.command_line(self.xml, CLI, values, nodes)
        r = run(args, self.dir)
        self.assertEqual(r.returncode, 0, "%s\n%s" % (" ".join(args), r.stderr))
        self.assertEqual(r.stderr, "")
        self.check_progress(r.stdout)
        return args, discinterp.read_image(nodes["outputVolume"])[0]

    def check_progress(self, out):
        """The progress lines Slicer parses (vtkSlicerCLIModuleLogic reads <filter-progress>):
        one start first, one end last, values in [0, 1] that never decrease and end at 1."""
        start = re.compile(r"<filter-start><filter-name>[^<]+</filter-name>(<filter-comment>[^<]*</filter-comment>)?"
                           r"</filter-start>$")
        progress = re.compile(r"<filter-progress>([^<]*)</filter-progress>$")
        end = re.compile(r"<filter-end><filter-name>[^<]+</filter-name>(<filter-time>[^<]*</filter-time>)?"
                         r"</filter-end>$")
        lines = [line for line in out.splitlines() if "<filter-" in line]
        self.assertTrue(lines and start.match(lines[0]) and end.match(lines[-1]), out)
        values = [float(progress.match(line).group(1)) for line in lines[1:-1]]
        self.assertGreater(len(values), 1)
        self.assertEqual(values, sorted(values))
        self.assertTrue(0.0 <= values[0] and values[-1] == 1.0, values)

    def plain_run(self, args, name):
        r = run([CLI] + args + [self.path(name)], self.dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        return discinterp.read_image(self.path(name))[0]

    def test_label_map_with_surface_and_report(self):
        model, report = self.path("model.vtk"), self.path("report.json")
        args, dense = self.slicer_run({"report": report}, {"inputVolume": self.path("sparse.nrrd"),
                                                           "outputVolume": self.path("a.nrrd"), "surface": model})
        joined = " ".join(args)
        for expected in ("--method disc-aligned", "--axis auto", "--spacing 0", "--threads 0", "--progress"):
            self.assertIn(expected, joined)
        self.assertNotIn("--sections", joined)
        np.testing.assert_array_equal(dense, self.plain_run([self.path("sparse.nrrd")], "plain.nrrd"))
        self.assertGreater(dense.sum(), 1000)
        reader = vtk.vtkPolyDataReader()
        reader.SetFileName(model)
        reader.Update()
        self.assertGreater(reader.GetOutput().GetNumberOfPolys(), 100)
        with open(report) as f:
            self.assertGreater(json.load(f)["labels"][0]["mesh_volume_mm3"], 0.0)

    def check_sections(self, sections, grid_values, grid_nodes, plain_grid, name):
        values = dict(sections=sections, **grid_values)
        args, dense = self.slicer_run(values, dict(outputVolume=self.path(name + ".nrrd"), **grid_nodes))
        joined = " ".join(args)
        # Slicer's defaults for the label-map options are on the command line, and accepted.
        self.assertIn("--axis auto", joined)
        self.assertIn("--spacing", joined)
        self.assertNotIn("--input", joined)
        plain = self.plain_run(["--sections", sections] + plain_grid, name + "-plain.nrrd")
        np.testing.assert_array_equal(dense, plain)
        self.assertGreater(dense.sum(), 1000)
        return args

    def test_section_list_onto_a_spacing(self):
        args = self.check_sections(self.path("fan/sections.txt"), {"spacing": 1.0}, {}, ["--spacing", "1"], "list")
        self.assertIn("--spacing 1.0", " ".join(args))

    def test_section_list_onto_a_reference_grid(self):
        args = self.check_sections(self.path("fan/sections.txt"), {}, {"reference": self.path("truth.nrrd")},
                                   ["--reference", self.path("truth.nrrd")], "ref")
        self.assertIn("--spacing 0", " ".join(args))

    def test_tracked_sequence(self):
        self.check_sections(self.path("fan/fan.seq.mha"), {"spacing": 1.0}, {}, ["--spacing", "1"], "seq")

    def test_contour_file(self):
        self.check_sections(self.contours, {}, {"reference": self.path("truth.nrrd")},
                            ["--reference", self.path("truth.nrrd")], "contours")

    def test_label_map_and_sections_together_are_refused(self):
        args = slicer.command_line(self.xml, CLI, {"sections": self.path("fan/sections.txt")},
                                   {"inputVolume": self.path("sparse.nrrd"), "outputVolume": self.path("x.nrrd")})
        r = run(args, self.dir)
        self.assertEqual(r.returncode, 1)
        self.assertIn("two inputs", r.stderr)
        self.assertFalse(os.path.exists(self.path("x.nrrd")))

    def test_negative_control_label_map_at_index_0(self):
        # The earlier description: the sparse label map as index 0, mandatory in Slicer.
        legacy = self.xml.replace("<longflag>input</longflag>", "<index>0</index>", 1)
        legacy = legacy.replace("<index>0</index>\n      <description><![CDATA[The interpolated",
                                "<index>1</index>\n      <description><![CDATA[The interpolated", 1)
        self.assertNotEqual(legacy, self.xml)
        with self.assertRaises(slicer.SlicerRunError) as e:
            slicer.command_line(legacy, CLI, {"sections": self.path("fan/sections.txt"), "spacing": 1.0},
                                {"outputVolume": self.path("y.nrrd")})
        self.assertEqual(str(e.exception), 'No input data assigned to "Sparse label map"')

    def test_description_has_one_index_the_output(self):
        groups = slicer.parameter_groups(self.xml)
        indexed = [p.name for g in groups for p in g if p.index]
        self.assertEqual(indexed, ["outputVolume"])


def write_contours(path):
    """Closed circular contours of a sphere (radius 15 mm about (20, 20, 20)) on 7 axial planes,
    label 1, as VTK polylines with the cell array Label."""
    points, lines, labels = vtk.vtkPoints(), vtk.vtkCellArray(), vtk.vtkIntArray()
    labels.SetName("Label")
    for z in np.linspace(8.0, 32.0, 7):
        r = np.sqrt(max(15.0 ** 2 - (z - 20.0) ** 2, 0.0))
        if r < 1.0:
            continue
        ids = []
        for a in np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False):
            ids.append(points.InsertNextPoint(20.0 + r * np.cos(a), 20.0 + r * np.sin(a), z))
        lines.InsertNextCell(len(ids) + 1)
        for i in ids + ids[:1]:
            lines.InsertCellPoint(i)
        labels.InsertNextValue(1)
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetLines(lines)
    poly.GetCellData().AddArray(labels)
    writer = vtk.vtkPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(poly)
    writer.Write()


if __name__ == "__main__":
    CLI, PHANTOM = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1])
