// Mandel's problem, quarter model: x in [0, a], y in [0, b] (symmetry planes x = 0 and y = 0),
// drained traction-free side x = a, rigid frictionless impermeable plate on y = b.
// Structured triangles graded towards the drained side, where the pressure boundary layer forms.
//
// Parameters (gmsh -setnumber NAME VALUE): a, b half sizes; nx, ny cells; prog ratio of
// neighbouring cell widths along x (< 1: finer towards x = a).
If (!Exists(a))    a = 1;    EndIf
If (!Exists(b))    b = 1;    EndIf
If (!Exists(nx))   nx = 24;  EndIf
If (!Exists(ny))   ny = 8;   EndIf
If (!Exists(prog)) prog = 0.93; EndIf

Point(1) = {0, 0, 0};
Point(2) = {a, 0, 0};
Point(3) = {a, b, 0};
Point(4) = {0, b, 0};
Line(1) = {1, 2};  // bottom (symmetry)
Line(2) = {2, 3};  // right (drained)
Line(3) = {3, 4};  // top (plate)
Line(4) = {4, 1};  // left (symmetry)
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1} = nx + 1 Using Progression prog;
Transfinite Curve{3} = nx + 1 Using Progression 1/prog;
Transfinite Curve{2, 4} = ny + 1;
Transfinite Surface{1};

Physical Surface("rock") = {1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
