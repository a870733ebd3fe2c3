// Terzaghi consolidation column: x in [0, W], y in [0, H]; drained, loaded top (y = H),
// impermeable rigid base (y = 0), laterally confined sides. Structured (transfinite) triangles,
// graded towards the drained top where the pressure boundary layer forms at early times.
//
// Parameters (gmsh -setnumber NAME VALUE): H height, W width, ny cells along y, nx across,
// prog ratio of neighbouring cell heights (< 1: finer towards the top).
If (!Exists(H))    H = 10;   EndIf
If (!Exists(W))    W = 1;    EndIf
If (!Exists(ny))   ny = 40;  EndIf
If (!Exists(nx))   nx = 2;   EndIf
If (!Exists(prog)) prog = 0.95; EndIf

Point(1) = {0, 0, 0};
Point(2) = {W, 0, 0};
Point(3) = {W, H, 0};
Point(4) = {0, H, 0};
Line(1) = {1, 2};  // bottom
Line(2) = {2, 3};  // right
Line(3) = {3, 4};  // top
Line(4) = {4, 1};  // left
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve{1, 3} = nx + 1;
Transfinite Curve{2} = ny + 1 Using Progression prog;
Transfinite Curve{4} = ny + 1 Using Progression 1/prog;
Transfinite Surface{1};

Physical Surface("rock") = {1};
Physical Curve("bottom") = {1};
Physical Curve("right") = {2};
Physical Curve("top") = {3};
Physical Curve("left") = {4};
