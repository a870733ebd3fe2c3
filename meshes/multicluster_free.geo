// Multi-cluster scene with free fracture paths (issue #6): the domain of multicluster.geo (half
// model y >= 0 above the wellbore axis), with a fracturable zone [-Wz, Wz] x [0, Lz] around the
// clusters in which interfaces sit on every internal edge (mesh.fracturable_regions = ["zone"]),
// so fractures may deflect and branch. Short notch lines x = 5 k m (k = -4 ... 4), 0 <= y <= Ln,
// named "n-20", ..., "n20", give the perforations their initial direction (across S_hmin); the
// clusters at spacings 5, 10, 15 and 20 m all sit at their feet.
If (!Exists(W))  W  = 200;   EndIf  // domain half-width along the wellbore (m)
If (!Exists(H))  H  = 100;   EndIf  // domain height above the wellbore (m)
If (!Exists(Wz)) Wz = 26;    EndIf  // zone half-width (m)
If (!Exists(Lz)) Lz = 45;    EndIf  // zone height (m)
If (!Exists(Ln)) Ln = 2;     EndIf  // notch length (m)
If (!Exists(hf)) hf = 1.0;   EndIf  // element size in the zone (m)
If (!Exists(hc)) hc = 25;    EndIf  // element size at the far boundary (m)
If (!Exists(gr)) gr = 0.3;   EndIf  // size growth with the distance from the zone

nk = 9;
Point(1) = {-W, 0, 0, hc};
Point(2) = {-Wz, 0, 0, hf};
For k In {0 : nk - 1}
  Point(10 + k) = {-20 + 5 * k, 0, 0, hf};
  Point(30 + k) = {-20 + 5 * k, Ln, 0, hf};
EndFor
Point(3) = {Wz, 0, 0, hf};
Point(4) = {W, 0, 0, hc};
Point(5) = {W, H, 0, hc};
Point(6) = {-W, H, 0, hc};
Point(7) = {Wz, Lz, 0, hf};
Point(8) = {-Wz, Lz, 0, hf};

Line(1) = {1, 2};
Line(2) = {2, 10};
For k In {0 : nk - 2}
  Line(3 + k) = {10 + k, 11 + k};
EndFor
Line(11) = {10 + nk - 1, 3};
Line(12) = {3, 4};
Line(13) = {4, 5};
Line(14) = {5, 6};
Line(15) = {6, 1};
Line(16) = {3, 7};
Line(17) = {7, 8};
Line(18) = {8, 2};
For k In {0 : nk - 1}
  Line(20 + k) = {10 + k, 30 + k};
EndFor

// the zone, and the rock around it
Curve Loop(1) = {2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 16, 17, 18};
Plane Surface(1) = {1};
Curve{20 : 20 + nk - 1} In Surface{1};
Curve Loop(2) = {1, -18, -17, -16, 12, 13, 14, 15};
Plane Surface(2) = {2};

Field[1] = Distance;
Field[1].CurvesList = {16, 17, 18};
Field[1].Sampling = 400;
Field[2] = MathEval;
Field[2].F = Sprintf("Min(%g, %g + %g * F1)", hc, hf, gr);
Field[3] = Restrict;
Field[3].InField = 2;
Field[3].SurfacesList = {2};
Field[4] = MathEval;
Field[4].F = Sprintf("%g", hf);
Field[5] = Restrict;
Field[5].InField = 4;
Field[5].SurfacesList = {1};
Field[6] = Min;
Field[6].FieldsList = {3, 5};
Background Field = 6;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

Physical Surface("zone") = {1};
Physical Surface("rock") = {2};
For k In {0 : nk - 1}
  Physical Curve(Sprintf("n%g", -20 + 5 * k)) = {20 + k};
EndFor
Physical Curve("sym") = {1 : 11, 12};
Physical Curve("far") = {13, 14, 15};
Mesh.ElementOrder = 1;
