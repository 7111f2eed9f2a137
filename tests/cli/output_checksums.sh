#!/usr/bin/env bash
# output_checksums.sh ISOHULL WORKDIR: the CPU backend writes exactly the bytes recorded before
# the library was restructured (issue 9): a refactor keeps the output. The fields are
# same_backend_output.sh's, plus normals in .ply, a .vtu and a 6D .off; .obj, .npy and a 4D
# .vtu recorded before the writers were cut into parts (issue 16).
set -eu
isohull=$1 dir=$2
mkdir -p "$dir"
cd "$dir"
x() { local out=$1; shift; "$isohull" extract "$@" --backend cpu --quiet --out "$out"; }
x circle.off --expr "x^2+y^2" --dims 101,89 --iso 0.3
x gyroid.off --expr "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" --dims 45,41,37 --iso 0.1
x sphere4.off --expr "x^2+y^2+z^2+t^2" --dims 13,11,12,9 --iso 0.6
x sphere5.off --expr "x^2+y^2+z^2+t^2+u^2" --dims 7,6,5,6,5 --iso 0.7
x waves.ply --expr "sin(4*x)*cos(3*y)+z" --dims 41,37,29 --iso 0.2 --normals
x waves.vtu --expr "sin(4*x)*cos(3*y)+z" --dims 41,37,29 --iso 0.2
x six.off --expr "sin(3*x)+cos(2*y)+z*t-u+v" --dims 5,5,4,4,4,3 --iso 0.1
x gyroid.obj --expr "sin(6*x)*cos(6*y)+sin(6*y)*cos(6*z)+sin(6*z)*cos(6*x)" --dims 45,41,37 --iso 0.1
x waves.obj --expr "sin(4*x)*cos(3*y)+z" --dims 41,37,29 --iso 0.2 --normals
x sphere4.npy --expr "x^2+y^2+z^2+t^2" --dims 13,11,12,9 --iso 0.6
x sphere4.vtu --expr "x^2+y^2+z^2+t^2" --dims 13,11,12,9 --iso 0.6
sha256sum --quiet -c - <<'SUMS'
d11242848c603c1890942cbf54e5569b664b28c19665fbbf3d979fc4f118dcf4  circle.off
51c822caf060f701a2079128abf6bae2d0ea1f188f57e74437d5676945099e6e  gyroid.off
a4c1367efbb5b32b90daa25a86ca7a0e99942656069ba16804e2f54a543bdb24  sphere4.off
3c6933306f086f24613e7f9f9535751f52ca2ff637a8719d79d6f61f899660e1  sphere5.off
ce2a4e459c988acc7800e0ab734dcfafb92d2a51a10647c30c9bd0b76ab7ed9f  waves.ply
288d8b94213b0789c94ef19fd5abe00c881098422bf4ad213d0efa24de65c211  waves.vtu
ab1611422226da2214fee8563c3e91f2f7b5592caa376cadb86f16fb2c38f94b  six.off
7cad09bf9316c1390f89e2f6aaee5feaa948999709917834b23bb1bb689c3c78  gyroid.obj
7c4aa2362817353fa4adb83b221d4c3bce822f1803155121114e8383ea59f9e6  waves.obj
4c1902b7c6b010dad6157cf109bd176b8e22bc274ee373b4a3cec820d2c2de07  sphere4.simplices.npy
2176d3cfd63007ad21f226d1fb3df507f79fc623234ad415be720d3c50948f44  sphere4.vertices.npy
7a31209eb682d64f63ff4adef1ff5b086bb6474c2ff5ce1df0102b0fd4c75ad4  sphere4.vtu
SUMS
echo "checksums unchanged"
