function controller_matches_the_simulator(trace_dir)
  % adrcsm_controller (the MEX function) in a loop written here around the paper's nominal
  % plant (x1' = x2, x2' = sin(x1) + x2 + b u, classic RK4, u held over T), for each
  % controller of tests/c_api/nominal.toml, against the trace `adrcsm run` wrote for it in
  % trace_dir: u, e3_hat and x1 at every sample within 1e-12 (and reported to the bit).
  % Then the errors: a bad value, an unknown key, a bad handle.
  cases = {
    'BRL-RESO', struct('c1', 10, 'law', struct('type', 'brl', 'epsilon', 30, 'a', 0.5), ...
                       'observer', struct('type', 'reso', 'omega0', 10));
    'BRL-SAFE-USDE-ZOH', struct('c1', 10, 'u_max', 8, 'sampled_safe', true, ...
                                'law', struct('type', 'brl', 'epsilon', 30, 'a', 0.5), ...
                                'observer', struct('type', 'usde', 'k', 0.05, 'method', 'zoh'));
    'CRL-LESO', struct('c1', 10, 'b0', 1.2, 'law', struct('type', 'crl', 'epsilon', 20), ...
                       'observer', struct('type', 'leso', 'omega0', 30));
    'BRL-SLOPE', struct('c1', 10, 'sampled_safe', true, ...
                        'law', struct('type', 'brl', 'epsilon', 30, 'a', 0.5, 'kappa', 40, ...
                                      'layer', 0.01), ...
                        'observer', struct('type', 'reso', 'omega0', 10));
    'BRL-LAYER', struct('c1', 10, 'sampled_safe', true, ...
                        'law', struct('type', 'brl', 'epsilon', 30, 'a', 0.5, 'layer', 0.01), ...
                        'observer', struct('type', 'reso', 'omega0', 10));
    'PRL-IMPLICIT', struct('c1', 10, ...
                           'law', struct('type', 'prl', 'epsilon', 30, 'alpha', 0.5, ...
                                         'discretization', 'implicit'), ...
                           'observer', struct('type', 'reso', 'omega0', 10))};
  T = 1e-3;
  n = 2000;
  for c = 1:rows(cases)
    name = cases{c, 1};
    h = adrcsm_controller('create', cases{c, 2});
    x = [0.2; -0.1];
    u = zeros(n, 1); e3_hat = zeros(n, 1); x1 = zeros(n, 1);
    for k = 1:n
      t = (k - 1) * T;
      u(k) = adrcsm_controller('update', h, [sin(t) cos(t) -sin(t)], [x(1) x(2) + 0], T);
      st = adrcsm_controller('state', h);
      e3_hat(k) = st.e3_hat;
      x1(k) = x(1);
      x = rk4(x, u(k), T);
    end
    if adrcsm_controller('faults', h) != 0
      error('%s: faults %d', name, adrcsm_controller('faults', h));
    end
    adrcsm_controller('destroy', h);
    values = dlmread(fullfile(trace_dir, ['trace-' name '.csv']), ',', 1, 0);
    % columns t, x1, x2, xd, e1, e2, s, u, e3_hat, e3
    worst = max([max(abs(u - values(:, 8))), max(abs(e3_hat - values(:, 9))), ...
                 max(abs(x1 - values(:, 2)))]);
    same = all(typecast(u, 'uint64') == typecast(values(:, 8), 'uint64'));
    printf('%s: %d samples, largest difference %g (u bit for bit: %d)\n', name, n, worst, same);
    if !(worst <= 1e-12)
      error('%s: differs from the simulator by %g', name, worst);
    end
  end
  expect_error(@() adrcsm_controller('create', struct('c1', 10, ...
      'law', struct('type', 'brl', 'a', -1), 'observer', struct('type', 'reso', 'omega0', 10))), ...
      'BRL: a = -1 is outside the allowed range (0, inf)');
  expect_error(@() adrcsm_controller('create', struct('c1', 10, ...
      'law', struct('type', 'blr'), 'observer', struct('type', 'reso', 'omega0', 10))), ...
      ['no law ''blr''; the laws are: ' strjoin(adrcsm_controller('laws'), ', ')]);
  % Every law it lists is one it builds (with its defaults, without an observer).
  laws = adrcsm_controller('laws');
  for i = 1:numel(laws)
    h = adrcsm_controller('create', struct('c1', 10, 'law', struct('type', laws{i}), ...
        'observer', struct('type', 'none')));
    adrcsm_controller('destroy', h);
  end
  if !any(strcmp(laws, 'brl')) || !any(strcmp(adrcsm_controller('observers'), 'reso'))
    error('the lists miss brl or reso: %s; %s', strjoin(laws, ', '), ...
          strjoin(adrcsm_controller('observers'), ', '));
  end
  expect_error(@() adrcsm_controller('create', struct('c1', 10, ...
      'law', struct('type', 'brl', 'kappa', 50), 'observer', struct('type', 'none'))), ...
      'BRL: kappa belongs to the sampled-safe cap: set sampled_safe with it');
  expect_error(@() adrcsm_controller('update', 999, [0 0 0], [0 0], T), ...
               'no controller with handle 999');
  printf('errors: ok\n');
end

function x = rk4(x, u, h)
  f = @(y) [y(2) + 0; (sin(y(1)) + y(2)) + 1.0 * u];
  k1 = f(x);
  k2 = f(x + 0.5 * h * k1);
  k3 = f(x + 0.5 * h * k2);
  k4 = f(x + h * k3);
  x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
end
