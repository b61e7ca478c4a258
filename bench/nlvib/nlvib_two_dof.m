% NLvib example 02 (two masses in a chain with cubic springs), the harmonic-balance part of
% NLvib/EXAMPLES/02_twoDOFoscillator_cubicSpring/twoDOFoscillator_cubicSpring.m:
% H = 7, N = 4H+1, Omega 0.8 -> 1.4, ds = 0.02. The branch goes to nlvib_two_dof.csv (one
% row per point: harmonics in NLvib's order [a0(1:2), a1(1:2), b1(1:2), ...], then Omega).
nlvib = getenv('NLVIB');
if isempty(nlvib)
  nlvib = fullfile(pwd, '..', '..', '..', 'shared', 'peers', 'NLvib');
end
addpath(fullfile(nlvib, 'SRC'));
addpath(fullfile(nlvib, 'SRC', 'MechanicalSystems'));
mi = [1 .05]; ki = [1 .0453 0]; di = [.002 .013 0]; Fex1 = [.11;0];
nonlinear_elements{1} = struct('type','cubicSpring','stiffness',1,'force_direction',[1;0]);
nonlinear_elements{2} = struct('type','cubicSpring','stiffness',.0042,'force_direction',[1;-1]);
oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements,Fex1);
n = oscillator.n;
analysis = 'FRF';
H = 7; N = 4*H+1; Om_s = .8; Om_e = 1.4;
Q1 = (-Om_s^2*oscillator.M + 1i*Om_s*oscillator.D + oscillator.K)\Fex1;
y0 = zeros((2*H+1)*length(Q1),1);
y0(length(Q1)+(1:2*length(Q1))) = [real(Q1);-imag(Q1)];
ds = .02;
Sopt = struct('Dscale',[1e-0*ones(size(y0));Om_s]);
Solopt = optimset(optimset('fsolve'), 'Display', 'off', 'Jacobian', 'on', 'MaxIter', 50);
% NLVIB_TIGHT=1: fsolve to 1e-14 (for the agreement check; the timing uses the defaults).
tight = ~isempty(getenv('NLVIB_TIGHT'));
suffix = '';
if tight
  Solopt = optimset(Solopt, 'TolFun', 1e-14, 'TolX', 1e-14);
  suffix = '_tight';
end
tic; c0 = cputime;
X = solve_and_continue(y0, @(X) HB_residual(X,oscillator,H,N,analysis), ...
                       Om_s, Om_e, ds, Sopt, {}, Solopt);
t = toc; tc = cputime - c0;
printf('NLvib two-DOF: %d points in %.3f s (CPU %.3f s)\n', size(X,2), t, tc);
dlmwrite(['nlvib_two_dof' suffix '.csv'], X', 'precision', '%.16e');
fid = fopen(['nlvib_two_dof' suffix '_time.txt'], 'w'); fprintf(fid, '%.6f %.6f %d\n', t, tc, size(X,2)); fclose(fid);
