// Flat platen block (ASTM) for the default 50 mm disk, top platen in its local
// frame (fem/platen_meshes.h): contact face y = 0 facing -y, back face y = H.
// Quadrilaterals graded from h_c at the contact face to h_b at the back face.
// Physical groups: 1 = contact face, 2 = driven back face (Platens/FE/Contact
// boundary id, Back boundary id); the sides carry no group (boundary id 0).
W   = 0.050;   // width, m (= D)
H   = 0.010;   // height, m (0.2 D)
h_c = 0.001;   // element size at the contact face, m (~ mean particle diameter)
h_b = 0.004;   // element size at the back face, m

Point(1) = {-W/2, 0, 0, h_c};
Point(2) = { W/2, 0, 0, h_c};
Point(3) = { W/2, H, 0, h_b};
Point(4) = {-W/2, H, 0, h_b};
Point(5) = {0, 0, 0, h_c};
Line(1) = {1, 5};
Line(2) = {5, 2};
Line(3) = {2, 3};
Line(4) = {3, 4};
Line(5) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};

Physical Curve(1) = {1, 2};  // contact
Physical Curve(2) = {4};     // back
Physical Surface(10) = {1};

Mesh.Algorithm = 6;            // frontal-Delaunay, then recombined
Mesh.RecombineAll = 1;
Mesh.SubdivisionAlgorithm = 1; // all quadrilaterals
Mesh.MshFileVersion = 2.2;
