// Flat platen block for the default 50 mm x 25 mm cylinder (3D), top platen in
// its local frame: contact face y = 0 facing -y, back face y = H, z in
// [-t/2, t/2]. The 2D graded quadrilateral section extruded in 4 layers of
// hexahedra. Physical groups: 1 = contact face, 2 = back face.
W   = 0.050;
H   = 0.010;
t   = 0.025;
h_c = 0.002;
h_b = 0.005;

Point(1) = {-W/2, 0, -t/2, h_c};
Point(2) = { W/2, 0, -t/2, h_c};
Point(3) = { W/2, H, -t/2, h_b};
Point(4) = {-W/2, H, -t/2, h_b};
Line(1) = {1, 2};   // contact
Line(2) = {2, 3};
Line(3) = {3, 4};   // back
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Recombine Surface{1};
out[] = Extrude {0, 0, t} { Surface{1}; Layers{4}; Recombine; };
// out[0]: far end, out[1]: volume, out[2..5]: the surfaces swept by lines 1..4
Physical Surface(1) = {out[2]};
Physical Surface(2) = {out[4]};
Physical Volume(10) = {out[1]};

Mesh.Algorithm = 6;            // frontal-Delaunay triangles, recombined into quadrilaterals
Mesh.RecombineAll = 1;
Mesh.SubdivisionAlgorithm = 1;
Mesh.MshFileVersion = 2.2;
