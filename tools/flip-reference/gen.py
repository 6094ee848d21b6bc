import sys
def p1(w,h,shift):
    out=[]
    for j in range(h):
        for i in range(w):
            v=255 if (16+shift<=i<48+shift and 16<=j<48) else 0
            out += [v,v,v]
    return out
def p2ref(w,h):
    out=[]
    for j in range(h):
        for i in range(w):
            out += [(i*37+j*11)%256, (i*13+j*29)%256, (i*i+j*j)%256]
    return out
def p2test(w,h):
    r=p2ref(w,h); out=[]
    for j in range(h):
        for i in range(w):
            o=(i*7+j*3)%31
            k=3*(j*w+i)
            out += [min(255,r[k]+o), max(0,r[k+1]-o), r[k+2]]
    return out
case=sys.argv[1]
if case=='p1':
    w=h=64; a=p1(w,h,0); b=p1(w,h,1); ppd=67.02064327658225
elif case=='p2':
    w=h=32; a=p2ref(w,h); b=p2test(w,h); ppd=67.02064327658225
elif case=='p3':
    w=h=32; a=p2ref(w,h); b=p2test(w,h); ppd=30.0
elif case=='bw':
    w=h=8; a=[255]*(w*h*3); b=[0]*(w*h*3); ppd=67.02064327658225
print(ppd,w,h); print(' '.join(map(str,a))); print(' '.join(map(str,b)))
