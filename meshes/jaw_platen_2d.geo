// ISRM curved jaw for the default 50 mm disk (R = 25 mm), top jaw in its local
// frame (fem/platen_meshes.h): the contact face is the arc of radius
// R_j = 1.5 R centred at (0, -R_j) (concave toward the disk), highest point (0, 0), half angle 0.5 rad seen
// from its centre; flat back face y = H. Quadrilaterals graded from h_c at the
// arc to h_b at the back. Physical groups: 1 = contact arc, 2 = back face.
R   = 0.025;
Rj  = 1.5 * R;
a   = 0.5;      // half angle, rad
H   = 0.010;    // height on the axis, m
h_c = 0.001;
h_b = 0.004;

xe = Rj * Sin(a);
ye = Rj * Cos(a) - Rj;   // < 0: the arc wraps around the disk
Point(1) = {-xe, ye, 0, h_c};
Point(2) = {0, 0, 0, h_c};
Point(3) = { xe, ye, 0, h_c};
Point(4) = { xe, H, 0, h_b};
Point(5) = {-xe, H, 0, h_b};
Point(6) = {0, -Rj, 0, h_b};  // centre of the arc (on the disk side)
Circle(1) = {1, 6, 2};
Circle(2) = {2, 6, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};

Physical Curve(1) = {1, 2};  // contact arc
Physical Curve(2) = {4};     // back
Physical Surface(10) = {1};

Mesh.Algorithm = 6;            // frontal-Delaunay triangles, recombined into quadrilaterals
Mesh.RecombineAll = 1;
Mesh.SubdivisionAlgorithm = 1;
Mesh.MshFileVersion = 2.2;
