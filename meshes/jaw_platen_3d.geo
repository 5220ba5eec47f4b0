// ISRM curved jaw for the default 50 mm x 25 mm cylinder (3D), top jaw in its
// local frame: contact face the cylinder of radius R_j = 1.5 R about the axis
// (0, -R_j, z) (concave toward the disk), highest line (0, 0, z), half angle 0.5 rad; back face y = H;
// z in [-t/2, t/2]. The structured 2D section extruded in 4 layers of hexahedra.
// Physical groups: 1 = contact face, 2 = back face.
R   = 0.025;
Rj  = 1.5 * R;
a   = 0.5;
H   = 0.010;
t   = 0.025;
h_c = 0.002;
h_b = 0.005;

xe = Rj * Sin(a);
ye = Rj * Cos(a) - Rj;   // < 0: the arc wraps around the disk
Point(1) = {-xe, ye, -t/2, h_c};
Point(2) = { xe, ye, -t/2, h_c};
Point(3) = { xe, H, -t/2, h_b};
Point(4) = {-xe, H, -t/2, h_b};
Point(5) = {0, -Rj, -t/2, h_b};  // centre of the arc (on the disk side)
Circle(1) = {1, 5, 2};  // contact arc (angle 2a < pi)
Line(2) = {2, 3};
Line(3) = {3, 4};       // back
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
// structured section (unstructured recombination leaves triangles, i.e. prisms,
// which deal.II does not read): 17 nodes along the arc and the back, 6 across,
// cells growing by 1.3 from the contact face to the back
Transfinite Curve{1, 3} = 17;
Transfinite Curve{2} = 6 Using Progression 1.3;
Transfinite Curve{4} = 6 Using Progression 1/1.3;
Transfinite Surface{1};
Recombine Surface{1};
out[] = Extrude {0, 0, t} { Surface{1}; Layers{4}; Recombine; };
Physical Surface(1) = {out[2]};
Physical Surface(2) = {out[4]};
Physical Volume(10) = {out[1]};

Mesh.Algorithm = 6;            // frontal-Delaunay triangles, recombined into quadrilaterals
Mesh.RecombineAll = 1;
Mesh.SubdivisionAlgorithm = 1;
Mesh.MshFileVersion = 2.2;
