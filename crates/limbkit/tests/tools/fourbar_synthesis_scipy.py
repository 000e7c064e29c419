"""Independent cross-check of limbkit's default four-bar synthesis study (not used by the tests at
run time; the tests quote its result).

Same problem as crates/limbkit/studies/fourbar.toml, written from the equations in
src/mechanism/fourbar/synthesis.rs's module docs with numpy complex arithmetic, solved with
scipy's differential evolution (a different optimiser from limbkit's PSO): Schwartz 2008
free-speed mean knee curve (2 % steps, the 100 % point dropped), plus branch, knee = -theta2,
crank once per cycle at constant speed CCW, r1 = 30 mm fixed, mu_min = 40 deg, |0.95 tau ratio|
>= 84 N m / 39.354 N m over 0-20 % of the cycle, crank-rocker; constraints by a penalty.

Run with numpy 2.4.6, scipy 1.17.1: `python3 fourbar_synthesis_scipy.py`. Output (5 seeds):
RMS 8.589994 deg at r2 = 84.61, r3 = 41.31, rb = 89.25 mm, theta0 = 0.358 deg, phase0 = 166.71 deg
(mu_min active); Table 5 with its best crank phase (0.1 deg scan): RMS 19.2375 deg at 166.3 deg.
"""
import numpy as np, csv
from scipy.optimize import differential_evolution
import os
HERE=os.path.dirname(os.path.abspath(__file__))
rows=list(csv.DictReader(open(os.path.join(HERE,'../../../../data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv'))))
pct=np.array([float(r['gait_cycle_pct']) for r in rows]); q=np.radians([float(r['Free_knee_mean_deg']) for r in rows])
pct,q=pct[:-1],q[:-1]
ph=pct/100
def knee(x):
    r1,r2,r3,rb,t0,p0=x
    t1=p0+2*np.pi*ph
    A=r1*np.exp(1j*t1); C=rb*np.exp(1j*t0)
    d=np.abs(C-A); e=(C-A)/d; a=(d*d+r2*r2-r3*r3)/(2*d); h2=r2*r2-a*a
    h=np.sqrt(np.maximum(h2,0)); B=A+a*e-h*(1j*e)
    t2=np.angle(B-A); t3=np.angle(B-C)
    return -t2, t3, t1, h2
def f(x, mu_min=np.radians(40), req=84/39.354):
    r1,r2,r3,rb,t0,p0=x
    g1=max(r1+rb-(r2+r3), abs(r2-r3)-abs(r1-rb))/(r2+r3)
    qq,t3,t1,h2=knee(x)
    e=np.angle(np.exp(1j*(qq-q)))
    e[h2<0]=np.pi
    obj=np.sqrt(np.mean(e**2))
    mu=lambda d: np.arccos(np.clip((r2*r2+r3*r3-d*d)/(2*r2*r3),-1,1))
    g2=mu_min-min(mu(abs(r1-rb)), np.pi-mu(r1+rb)) if g1<=0 else mu_min
    t2=-qq
    st=ph<0.2
    tr=np.abs(0.95*r2*np.sin(t3-t2)/(r1*np.sin(t1-t3)))[st]
    g3=1-min(tr.min(),1e6)/req
    g4=max((2*(min(x[:4])+max(x[:4]))-sum(x[:4]))/sum(x[:4]), (r1-min(r2,r3,rb))/r1)
    return obj,[g1,g2,g3,g4]
def pen(x, w=100, use_torque=True):
    o,g=f(x)
    if not use_torque: g=g[:2]+g[3:]
    return o+w*sum(max(0,v) for v in g)
b=[(30,30),(20,150),(20,150),(20,150),(-2*np.pi,2*np.pi),(-2*np.pi,2*np.pi)]
for ut in [True]:
  for seed in range(5):
    r=differential_evolution(pen,b,seed=seed,maxiter=600,tol=1e-10,polish=True,args=(100,ut))
    o,g=f(r.x); print(ut, np.degrees(o), np.round(g,4), np.round(r.x[:4],2), np.degrees(r.x[4:]))
# table5 best phase
x5=[30,56.624,66,66.193,0.43706,0]
best=min(((f(x5[:5]+[p])[0],p) for p in np.linspace(-np.pi,np.pi,3601)))
print('table5', np.degrees(best[0]), np.degrees(best[1]), f(x5[:5]+[best[1]])[1])
