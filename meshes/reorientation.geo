// Reorientation: a short notch at angle th to the x axis (S_Hmax) through the injection point at
// the origin, inside an unstructured fracturable zone [-Lz, Lz] x [-bz, bz] (interfaces on every
// internal edge: the wings choose their paths), full model (no symmetry: the inclined notch has
// none), square domain of half-width R with clamped far boundaries. Used by
// cases/reorientation.toml (defaults: meshes/reorientation.msh, a notch of one element per side)
// and, with -setnumber Lz 0.6 -setnumber bz 0.4, by tests/reorientation.rs
// (meshes/reorientation_small.msh).
//
// Parameters (override on the gmsh command line with -setnumber NAME VALUE):
If (!Exists(R))  R  = 100;   EndIf  // domain half-size (m)
If (!Exists(Lz)) Lz = 1.5;   EndIf  // half-length of the fracturable zone (m)
If (!Exists(bz)) bz = 0.75;  EndIf  // half-width of the fracturable zone (m)
If (!Exists(a))  a  = 0.1;   EndIf  // notch half-length (m)
If (!Exists(th)) th = 45;    EndIf  // notch angle to the x axis (degrees)
If (!Exists(hf)) hf = 0.1;   EndIf  // element size in the zone (m)
If (!Exists(hc)) hc = 25;    EndIf  // element size at the far boundary (m)
If (!Exists(gr)) gr = 0.5;   EndIf  // size grows by about this fraction of the distance

c = Cos(th * Pi / 180); s = Sin(th * Pi / 180);
Point(1) = {0, 0, 0, hf};
Point(2) = {a * c, a * s, 0, hf};
Point(3) = {-a * c, -a * s, 0, hf};
Point(4) = {-Lz, -bz, 0, hf};
Point(5) = {Lz, -bz, 0, hf};
Point(6) = {Lz, bz, 0, hf};
Point(7) = {-Lz, bz, 0, hf};
Point(8) = {-R, -R, 0, hc};
Point(9) = {R, -R, 0, hc};
Point(10) = {R, R, 0, hc};
Point(11) = {-R, R, 0, hc};
Line(1) = {3, 1};
Line(2) = {1, 2};
Line(3) = {4, 5};
Line(4) = {5, 6};
Line(5) = {6, 7};
Line(6) = {7, 4};
Line(7) = {8, 9};
Line(8) = {9, 10};
Line(9) = {10, 11};
Line(10) = {11, 8};
Curve Loop(1) = {3, 4, 5, 6};
Plane Surface(1) = {1};
Curve{1, 2} In Surface{1};
Point{1} In Surface{1};
Curve Loop(2) = {7, 8, 9, 10};
Plane Surface(2) = {2, 1};

// size: hf in the zone, growing linearly with the distance from it outside
Field[1] = Distance;
Field[1].CurvesList = {3, 4, 5, 6};
Field[1].Sampling = 400;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g, %g + %g * F1)", hc, hf, gr);
Field[3] = Box;
Field[3].VIn = hf;
Field[3].VOut = hc;
Field[3].XMin = -Lz; Field[3].XMax = Lz;
Field[3].YMin = -bz; Field[3].YMax = bz;
Field[4] = Min;
Field[4].FieldsList = {2, 3};
Background Field = 4;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm = 6;

Physical Surface("zone") = {1};
Physical Surface("rock") = {2};
Physical Curve("notch") = {1, 2};
Physical Curve("far") = {7, 8, 9, 10};
Physical Point("inj") = {1};
Mesh.ElementOrder = 1;
