// KGD on a free path: half model x >= 0 (symmetry plane x = 0 through the injection point) with
// a fracturable zone [0, Lz] x [-bz, bz] around the expected path, meshed UNSTRUCTURED (no line
// along y = 0 beyond the notch: the fracture chooses its path among the zone's edges). A short
// prescribed line "notch" from the injection point (0, 0) to (ln, 0) carries the initial notch.
// Square domain of half-width R, clamped far boundaries. Used by cases/kgd_free.toml.
//
// Parameters (override on the gmsh command line with -setnumber NAME VALUE):
If (!Exists(R))  R  = 200;   EndIf  // domain half-size (m)
If (!Exists(Lz)) Lz = 10;    EndIf  // length of the fracturable zone (m)
If (!Exists(bz)) bz = 1.0;   EndIf  // half-width of the fracturable zone (m)
If (!Exists(ln)) ln = 1.0;   EndIf  // notch length (m)
If (!Exists(hf)) hf = 0.15;  EndIf  // element size in the zone (m)
If (!Exists(hc)) hc = 40;    EndIf  // element size at the far boundary (m)
If (!Exists(gr)) gr = 1.0;   EndIf  // size grows by about this fraction of the distance

Point(1) = {0, 0, 0, hf};
Point(2) = {ln, 0, 0, hf};
Point(3) = {0, bz, 0, hf};
Point(4) = {Lz, bz, 0, hf};
Point(5) = {Lz, -bz, 0, hf};
Point(6) = {0, -bz, 0, hf};
Point(7) = {0, R, 0, hc};
Point(8) = {R, R, 0, hc};
Point(9) = {R, -R, 0, hc};
Point(10) = {0, -R, 0, hc};

Line(1) = {1, 2};    // notch
Line(2) = {1, 3};    // symmetry plane in the zone, upper
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 1};    // symmetry plane in the zone, lower
Line(7) = {3, 7};    // symmetry plane outside the zone
Line(8) = {7, 8};
Line(9) = {8, 9};
Line(10) = {9, 10};
Line(11) = {10, 6};

Curve Loop(1) = {2, 3, 4, 5, 6};
Plane Surface(1) = {1};
Curve{1} In Surface{1};
Curve Loop(2) = {7, 8, 9, 10, 11, -5, -4, -3};
Plane Surface(2) = {2};

// size: hf in the zone, growing linearly with the distance from it outside
Field[1] = Distance;
Field[1].CurvesList = {3, 4, 5};
Field[1].Sampling = 2000;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g, %g + %g * F1)", hc, hf, gr);
Field[3] = Box;
Field[3].VIn = hf;
Field[3].VOut = hc;
Field[3].XMin = 0; Field[3].XMax = Lz;
Field[3].YMin = -bz; Field[3].YMax = bz;
Field[4] = Min;
Field[4].FieldsList = {2, 3};
Background Field = 4;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;  // Frontal-Delaunay: unstructured, no alignment with y = 0

Physical Surface("zone") = {1};
Physical Surface("rock") = {2};
Physical Curve("notch") = {1};
Physical Curve("sym") = {2, 6, 7, 11};
Physical Curve("far") = {8, 9, 10};
Physical Point("inj") = {1};
Mesh.ElementOrder = 1;
