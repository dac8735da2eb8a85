// Double-edge notched specimen, written by tools/fe/notched_reference.py. Units mm.
W = 10.0; L = 13.4; r = 1.5; c = 0.2; yn = 6.7;
hr = 0.05;   // element size at the notch roots
hf = 0.25;    // element size far from them
a = Sqrt(r^2 - c^2);   // half the notch mouth on the long sides
Point(1) = {0, 0, 0};        Point(2) = {W, 0, 0};
Point(3) = {W, yn - a, 0};   Point(4) = {W - (r - c), yn, 0};   // right root
Point(5) = {W, yn + a, 0};   Point(6) = {W, L, 0};
Point(7) = {0, L, 0};        Point(8) = {0, yn + a, 0};
Point(9) = {r - c, yn, 0};   Point(10) = {0, yn - a, 0};        // left root
Point(11) = {-c, yn, 0};     Point(12) = {W + c, yn, 0};       // notch centres
Line(1) = {1, 2};  Line(2) = {2, 3};
Circle(3) = {3, 12, 4};  Circle(4) = {4, 12, 5};
Line(5) = {5, 6};  Line(6) = {6, 7};  Line(7) = {7, 8};
Circle(8) = {8, 11, 9};  Circle(9) = {9, 11, 10};
Line(10) = {10, 1};
Line(11) = {9, 4};   // the ligament, y = yn
Curve Loop(1) = {1, 2, 3, -11, 9, 10};  Plane Surface(1) = {1};
Curve Loop(2) = {11, 4, 5, 6, 7, 8};    Plane Surface(2) = {2};
Physical Surface("SOLID", 1) = {1, 2};
Physical Curve("BOTTOM", 11) = {1};
Physical Curve("TOP", 12) = {6};
Physical Curve("LIGAMENT", 13) = {11};
Physical Curve("NOTCHL", 14) = {8, 9};
Physical Curve("NOTCHR", 15) = {3, 4};
Field[1] = Distance;  Field[1].PointsList = {4, 9};
Field[2] = Threshold; Field[2].InField = 1;
Field[2].SizeMin = hr; Field[2].SizeMax = hf;
Field[2].DistMin = 0.3; Field[2].DistMax = 4.0;
Background Field = 2;
Mesh.MeshSizeFromPoints = 0; Mesh.MeshSizeFromCurvature = 0; Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeMax = hf;
Mesh.Algorithm = 6;          // Frontal-Delaunay
Mesh.ElementOrder = 2;       // 6-node triangles, mid-side nodes on the notch arcs
Mesh.SecondOrderLinear = 0;
General.NumThreads = 1;
