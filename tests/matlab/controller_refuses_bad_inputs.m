function controller_refuses_bad_inputs()
  % adrcsm_controller refuses, with the argument's or the field's name: a sparse or complex
  % number and a char array of more than one row (the MEX API reads a sparse array's
  % nonzeros, a complex number's real part, a char matrix column by column), a field of cfg
  % it does not know (u_max misspelt would be no saturation), and the handle of a destroyed
  % controller, also once another controller took its slot.
  T = 1e-3;
  cfg = struct('c1', 10, 'law', struct('type', 'crl', 'epsilon', 20), ...
               'observer', struct('type', 'none'));
  h = adrcsm_controller('create', cfg);
  u = adrcsm_controller('update', h, [1 0 0], [0 0], T);
  expect_error(@() adrcsm_controller('update', h, sparse([1 0 0]), [0 0], T), ...
               'the reference [xd xd_dot xd_ddot] must be a full array, not sparse');
  expect_error(@() adrcsm_controller('update', h, [1 0 0], sparse([0 0.5]), T), ...
               'the measurement [y y_dot] must be a full array, not sparse');
  expect_error(@() adrcsm_controller('update', h, [1 0 0], [0 0], sparse(T)), ...
               'T must be a full array, not sparse');
  expect_error(@() adrcsm_controller('update', h, complex([1 0 0], [0 1 0]), [0 0], T), ...
               'the reference [xd xd_dot xd_ddot] must be real, not complex');
  expect_error(@() adrcsm_controller('update', h, [1 0 0], [0 0], complex(T, 0)), ...
               'T must be real, not complex');
  expect_error(@() adrcsm_controller('update', sparse(h), [1 0 0], [0 0], T), ...
               'the controller handle must be a full array, not sparse');
  expect_error(@() adrcsm_controller('update', complex(h, 0), [1 0 0], [0 0], T), ...
               'the controller handle must be real, not complex');
  expect_error(@() adrcsm_controller(['update'; 'faults'], h), ...
               'CMD must be a text of one row, not a char array of 2 rows');
  % The refused calls changed nothing: the next command is the one a fresh controller gives
  % at its second sample.
  v = adrcsm_controller('update', h, [1 0 0], [0 0], T);
  g = adrcsm_controller('create', cfg);
  adrcsm_controller('update', g, [1 0 0], [0 0], T);
  if v != adrcsm_controller('update', g, [1 0 0], [0 0], T)
    error('a refused update changed the controller');
  end
  adrcsm_controller('destroy', g);
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'u_max', sparse(5))), ...
               'cfg.u_max must be a full array, not sparse');
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'c1', complex(10, 1))), ...
               'cfg.c1 must be real, not complex');
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'law', ...
      struct('type', 'crl', 'epsilon', sparse(20)))), ...
      'cfg.law.epsilon must be a full array, not sparse');
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'law', ...
      struct('type', ['crl'; 'prl'], 'epsilon', 20))), ...
      'cfg.law.type must be a text of one row, not a char array of 2 rows');
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'observer', ...
      struct('type', 'reso', 'omega0', 10, 'method', ['zoh'; 'zoh']))), ...
      'cfg.observer.method must be a text of one row, not a char array of 2 rows');
  printf('sparse, complex and char matrices: refused\n');

  % Unknown fields of cfg; the known ones act (u_max = 5 saturates the command of 20).
  fields = 'its fields are: c1, b0, u_max, sampled_safe, law, observer';
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'umax', 5)), ...
               ['cfg: no field ''umax''; ' fields]);
  expect_error(@() adrcsm_controller('create', setfield(cfg, 'sampledsafe', true)), ...
               ['cfg: no field ''sampledsafe''; ' fields]);
  s = adrcsm_controller('create', setfield(cfg, 'u_max', 5));
  if u != 20 || adrcsm_controller('update', s, [1 0 0], [0 0], T) != 5
    error('u = %g without u_max, %g with u_max = 5', u, adrcsm_controller('update', s, [1 0 0], [0 0], T));
  end
  adrcsm_controller('destroy', s);
  printf('unknown cfg fields: refused\n');

  % A destroyed controller's handle, also once its slot holds the next controller.
  adrcsm_controller('destroy', h);
  destroyed = sprintf('the controller with handle %d was destroyed', h);
  expect_error(@() adrcsm_controller('update', h, [1 0 0], [0 0], T), destroyed);
  h2 = adrcsm_controller('create', cfg);
  if mod(h2 - 1, 256) != mod(h - 1, 256) || h2 == h
    error('handle %d after %d: expected the same slot, another handle', h2, h);
  end
  expect_error(@() adrcsm_controller('update', h, [1 0 0], [0 0], T), destroyed);
  expect_error(@() adrcsm_controller('state', h), destroyed);
  expect_error(@() adrcsm_controller('destroy', h), destroyed);
  if adrcsm_controller('update', h2, [1 0 0], [0 0], T) != u
    error('the new controller did not start afresh');
  end
  expect_error(@() adrcsm_controller('faults', h2 + 256), ...
               sprintf('no controller with handle %d', h2 + 256));
  adrcsm_controller('destroy', h2);
  expect_error(@() adrcsm_controller('reset', h2), ...
               sprintf('the controller with handle %d was destroyed', h2));
  printf('handles %d and %d of one slot: the destroyed one refused\n', h, h2);
end
