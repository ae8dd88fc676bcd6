import numpy as np
def rx(a): c,s=np.cos(a),np.sin(a); return np.array([[1,0,0,0],[0,c,-s,0],[0,s,c,0],[0,0,0,1]])
def rz(a): c,s=np.cos(a),np.sin(a); return np.array([[c,-s,0,0],[s,c,0,0],[0,0,1,0],[0,0,0,1]])
def tx(a): T=np.eye(4); T[0,3]=a; return T
def tz(a): T=np.eye(4); T[2,3]=a; return T
def dh(al,a,th,d): return rx(al)@tx(a)@rz(th)@tz(d)
L1,L2,L3=0.06,0.06,0.03
hp=np.pi/2
offs={'LF':(hp,-hp),'RF':(-hp,hp),'LH':(hp,hp),'RH':(-hp,-hp)}
def fk(leg,q,t=np.zeros(6)):
    o1,o4=offs[leg]
    T=dh(0,0,o1,0)@dh(hp,0,q[0],0)@dh(-hp,0,q[1],0)@dh(0,L1,o4,0)
    T=T@dh(np.arctan(t[1]/L1),t[1],np.arctan(t[0]/L1),t[0]) if False else T
    # deflection pseudo-joint link1 (wx=t1x, wz=t1z): RotX(atan(wz/L)) TransX(wx) RotZ(atan(wx/L)) TransZ(wz)
    T=T@dh(np.arctan(t[0]/L1),t[1],np.arctan(t[1]/L1),t[0]) if False else T
    def defl(wx,wz,L): return rx(np.arctan(wz/L))@tx(wx)@rz(np.arctan(wx/L))@tz(wz)
    T=T@defl(t[1],t[0],L1)@dh(0,0,q[2],0)@dh(-hp,L2,hp,0)@defl(t[3],t[2],L2)@dh(-hp,L3,0,0)@defl(t[5],t[4],L3)
    return T[:3,3]
def fkf(leg,q):
    q1,q2,q3=q; s1,c1,s2,c2=np.sin(q1),np.cos(q1),np.sin(q2),np.cos(q2); s23,c23=np.sin(q2+q3),np.cos(q2+q3)
    if leg=='LF': return np.array([-L1*s2+L2*c23, c1*(L1*c2+L2*s23)+L3*s1, s1*(L1*c2+L2*s23)-L3*c1])
    if leg=='RF': return np.array([L1*s2+L2*c23, c1*(-L1*c2+L2*s23)-L3*s1, s1*(L1*c2-L2*s23)-L3*c1])
    if leg=='LH': return np.array([-L1*s2-L2*c23, c1*(L1*c2-L2*s23)+L3*s1, s1*(L1*c2-L2*s23)-L3*c1])
    if leg=='RH': return np.array([L1*s2-L2*c23, -c1*(L1*c2+L2*s23)-L3*s1, s1*(L1*c2+L2*s23)-L3*c1])
rng=np.random.default_rng(0)
for leg in offs:
    print(leg, fk(leg,[0,0,0]))
    for _ in range(3):
        q=rng.uniform(-0.5,0.5,3); print('  diff', np.abs(fk(leg,q)-fkf(leg,q)).max())

K=np.array([401.8,218.6,516.2,302.7,973.5,881.4]); Kq=3e4
def jac(f,x,h=1e-7):
    f0=f(x); J=np.zeros((len(f0),len(x)))
    for i in range(len(x)):
        e=np.zeros(len(x)); e[i]=h; J[:,i]=(f(x+e)-f(x-e))/(2*h)
    return J
def solve(leg,target,F):
    def res(x):
        q,t=x[:3],x[3:]
        p=lambda v: fk(leg,v[:3],v[3:])
        J=jac(p,x,1e-6)  # 3x9: q then t
        r1=p(x)-target
        r2=K*t - J[:,3:].T@F
        return np.concatenate([r1,r2])
    x=np.zeros(9)
    for it in range(30):
        r=res(x); 
        if np.abs(r).max()<1e-12: break
        x=x-np.linalg.solve(jac(res,x,1e-6),r)
    q,t=x[:3],x[3:]
    Jq=jac(lambda v: fk(leg,v,t), q)
    Q=q-Jq.T@F/Kq
    return q,t,Q
q,t,Q=solve('RF',np.array([0.06,-0.06,-0.03]),np.array([0,0,-2.3608]))
print('t mm',t*1e3,'Q',Q,'cmd foot',fk('RF',Q))
