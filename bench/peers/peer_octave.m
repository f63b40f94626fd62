% The closed loop of bench/loop_bench (a) written as a MATLAB user would (runs in GNU
% Octave and in MATLAB): column state vector, a plant function, RK4 in vector form.
%
% Paper's unmatched plant x1' = x2 + sin(x1), x2' = 10 sin(0.5 x1) + cos(x2) + u (b = 1,
% x(0) = 0); BRL (c1 = 10, eps = 30, a = 0.5) + RESO (w0 = 10, forward Euler, z-form);
% xd = sin(t); T = 1 ms; one classic RK4 step a period; 10 s = 10000 samples.
%
%   octave-cli --norc --quiet --eval "addpath('bench/peers'); peer_octave(1.0)"
%
% Runs once for the result, then times runs until MIN_SECONDS (default 1) have passed, and
% prints final_e1 (17 significant digits), seconds_per_sample (fastest run / 10000), runs.
function peer_octave(min_seconds)
  if nargin < 1
    min_seconds = 1.0;
  end
  [e1, n] = run_loop();
  best = inf;
  total = 0;
  runs = 0;
  while runs < 1 || total < min_seconds
    t0 = tic;
    run_loop();
    dt = toc(t0);
    best = min(best, dt);
    total = total + dt;
    runs = runs + 1;
  end
  fprintf('final_e1 = %.17g\n', e1);
  fprintf('seconds_per_sample = %.6g\n', best / n);
  fprintf('runs = %d\n', runs);
end

function [e1, N] = run_loop()
  T = 1e-3;        % sample time [s]
  N = 10000;       % samples (10 s)
  c1 = 10;         % surface slope
  epsilon = 30;    % BRL gain
  a = 0.5;         % BRL cycloid radius
  w0 = 10;         % RESO bandwidth
  b0 = 1;          % nominal input gain
  b = 1;           % true input gain
  x = [0; 0];
  z = 0;
  e1 = 0;
  h = T;
  for k = 0:N-1
    t = k * T;
    xd = sin(t);
    xd_dot = cos(t);
    xd_ddot = -sin(t);
    e1 = xd - x(1);
    e2 = xd_dot - (x(2) + sin(x(1)));
    s = c1 * e1 + e2;
    if k == 0
      z = -w0 * e2;  % e3_hat(0) = 0
    end
    e3_hat = z + w0 * e2;
    u = (c1 * e2 + xd_ddot + e3_hat + epsilon * brachistochrone(s, a)) / b0;
    z = z + T * (-w0 * z + (-w0 * w0 * e2 + w0 * (b0 * u - xd_ddot)));
    k1 = plant(x, u, b);
    k2 = plant(x + 0.5 * h * k1, u, b);
    k3 = plant(x + 0.5 * h * k2, u, b);
    k4 = plant(x + h * k3, u, b);
    x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  end
end

function dx = plant(x, u, b)
  dx = [x(2) + sin(x(1)); 10 * sin(0.5 * x(1)) + cos(x(2)) + b * u];
end

function B = brachistochrone(s, a)
  m = abs(s);
  two_a = 2 * a;
  if m >= two_a
    B = pi / 2 * m;
  else
    B = sqrt(m * (two_a - m)) + two_a * asin(sqrt(m / two_a));
  end
  B = B * sign(s);
end
