// Multi-cluster scene (issue #6): the paper's 400 m x 200 m domain, half model y >= 0 cut along
// the wellbore axis (y = 0, a symmetry plane: every fracture grows symmetrically about the
// wellbore). The wellbore runs along x (along S_hmin); candidate fracture paths are straight lines
// x = 5 k m (k = -4 ... 4) from the wellbore to y = Lp, named "x-20", "x-15", ..., "x20", so three
// clusters at spacings 5, 10, 15 and 20 m all sit on paths. Lines that no cluster uses stay
// intact interfaces (stiff penalty: 1/1000 of the bulk compliance) and carry no fluid.
//
// Parameters (override with -setnumber NAME VALUE):
If (!Exists(W))  W  = 200;   EndIf  // domain half-width along the wellbore (m)
If (!Exists(H))  H  = 100;   EndIf  // domain height above the wellbore (m): the half model
If (!Exists(Lp)) Lp = 80;    EndIf  // length of the candidate paths (m)
If (!Exists(hf)) hf = 1.0;   EndIf  // element size along the paths (m)
If (!Exists(hc)) hc = 25;    EndIf  // element size at the far boundary (m)
If (!Exists(gr)) gr = 0.3;   EndIf  // size grows by about this fraction of the distance

nk = 9;
// bottom boundary y = 0: corners and the feet of the paths
Point(1) = {-W, 0, 0, hc};
For k In {0 : nk - 1}
  Point(10 + k) = {-20 + 5 * k, 0, 0, hf};
  Point(30 + k) = {-20 + 5 * k, Lp, 0, hf};
EndFor
Point(2) = {W, 0, 0, hc};
Point(3) = {W, H, 0, hc};
Point(4) = {-W, H, 0, hc};

Line(1) = {1, 10};
For k In {0 : nk - 2}
  Line(2 + k) = {10 + k, 11 + k};
EndFor
Line(10) = {10 + nk - 1, 2};
Line(11) = {2, 3};
Line(12) = {3, 4};
Line(13) = {4, 1};
For k In {0 : nk - 1}
  Line(20 + k) = {10 + k, 30 + k};
EndFor

Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13};
Plane Surface(1) = {1};
Curve{20 : 20 + nk - 1} In Surface{1};

Field[1] = Distance;
Field[1].CurvesList = {20 : 20 + nk - 1};
Field[1].Sampling = 400;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g, %g + %g * F1)", hc, hf, gr);
Background Field = 2;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

Physical Surface("rock") = {1};
For k In {0 : nk - 1}
  Physical Curve(Sprintf("x%g", -20 + 5 * k)) = {20 + k};
EndFor
Physical Curve("sym") = {1 : 10};
Physical Curve("far") = {11, 12, 13};
Mesh.ElementOrder = 1;
