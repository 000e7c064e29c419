"""Symbolic Lagrange-Euler derivation of the seed-001 prosthesis dynamics (Appendix A, corrected).

Geometry: Table 1 modified DH (l1, l3, d3). Inertial model implied by Appendix A:
link 1 COM (l1/2, 0, 0) in frame 1, link 2 COM (0, -d3/2, 0) in frame 2 (= d3/2 along z3),
link 3 COM (l3/2, 0, d3/2) in frame 3; inertia tensors diagonal in the link frames;
gravity g along +x0. Masses m1, m2, m3 kept separate (Appendix A's A1-A5 assume m2 = m3).

Prints D (mass matrix), C (C(q, qd) qd) and G as expressions. limbkit's
`chain::prosthesis::appendix_a_corrected` is a hand transcription of this output; it is tested
against RNEA/CRBA. Run: python3 derive_appendix_a.py (sympy >= 1.12).
"""
import sympy as sp

t1, t2, t3 = sp.symbols("theta1 theta2 theta3")
v1, v2, v3 = sp.symbols("v1 v2 v3")
l1, l3, d3, g = sp.symbols("l1 l3 d3 g", positive=True)
m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)
I = {k: sp.symbols(k) for k in
     "Ixx1 Iyy1 Izz1 Ixx2 Iyy2 Izz2 Ixx3 Iyy3 Izz3".split()}


def mdh(alpha, a, d, theta):
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    return sp.Matrix([
        [ct, -st, 0, a],
        [st * ca, ct * ca, -sa, -sa * d],
        [st * sa, ct * sa, ca, ca * d],
        [0, 0, 0, 1],
    ])


q = [t1, t2, t3]
qd = [v1, v2, v3]
T1 = mdh(0, 0, 0, t1)
T2 = T1 * mdh(0, l1, 0, t2)
T3 = T2 * mdh(sp.pi / 2, 0, 0, t3)
frames = [T1, T2, T3]
coms = [sp.Matrix([l1 / 2, 0, 0, 1]), sp.Matrix([0, -d3 / 2, 0, 1]), sp.Matrix([l3 / 2, 0, d3 / 2, 1])]
masses = [m1, m2, m3]
inert = [sp.diag(I["Ixx1"], I["Iyy1"], I["Izz1"]), sp.diag(I["Ixx2"], I["Iyy2"], I["Izz2"]),
         sp.diag(I["Ixx3"], I["Iyy3"], I["Izz3"])]
gvec = sp.Matrix([g, 0, 0])

D = sp.zeros(3, 3)
V = 0
for T, c, m, Ic in zip(frames, coms, masses, inert):
    R = T[:3, :3]
    pc = (T * c)[:3, 0]
    Jv = pc.jacobian(q)
    # angular velocity Jacobian from R^T dR/dt (body) -> world
    Jw = sp.zeros(3, 3)
    for j in range(3):
        dR = R.diff(q[j])
        S = sp.simplify(dR * R.T)
        Jw[:, j] = sp.Matrix([S[2, 1], S[0, 2], S[1, 0]])
    Iw = R * Ic * R.T
    D += m * Jv.T * Jv + Jw.T * Iw * Jw
    V += -m * (gvec.T * pc)[0, 0]
D = D.applyfunc(lambda e: sp.simplify(sp.trigsimp(e)))
G = sp.Matrix([sp.simplify(sp.diff(V, qi)) for qi in q])
C = sp.zeros(3, 1)
for k in range(3):
    s = 0
    for i in range(3):
        for j in range(3):
            cijk = sp.Rational(1, 2) * (sp.diff(D[k, j], q[i]) + sp.diff(D[k, i], q[j]) - sp.diff(D[i, j], q[k]))
            s += cijk * qd[i] * qd[j]
    C[k] = sp.simplify(sp.expand(s))
for i in range(3):
    for j in range(i, 3):
        print(f"D{i+1}{j+1} =", sp.factor_terms(D[i, j]))
for k in range(3):
    print(f"C{k+1} =", sp.factor_terms(C[k]))
for k in range(3):
    print(f"G{k+1} =", sp.factor_terms(G[k]))
